// Checks of inputs against each other, made where they enter a command, before any work.
#pragma once

#include <string>
#include <vector>

#include "pneumo/model/params.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::apps {

// The trajectory (`name`: its file, or "gains.json: /validation/trajectory") lies within the
// stroke of the model (`model_name` says whose) and, when `rig` is given (the rig plant),
// within the rig's end stops. FormatError naming the segment otherwise.
void CheckTrajectoryFits(const model::Trajectory& trajectory, const std::string& name,
                         const model::Model& model, const std::string& model_name,
                         const rig::RigParams* rig = nullptr);

// CheckWritable with the flag in front of the message ("--junit: cannot write ...").
void CheckOutput(const std::string& flag, const std::string& path);
// CheckDirectoryWritable, the same.
void CheckOutputDirectory(const std::string& flag, const std::string& dir);

// A file a command reads or writes, as its error names it: an input by what it is ("the gains
// file being validated", "a --flow bench file"), an output by its flag ("--junit").
struct CommandPath {
  std::string path;
  std::string name;
  // An output directory (--report, --plot): nothing the command reads or writes elsewhere may
  // lie inside it.
  bool directory{false};
};

// Before any work: no output is the same file as an input or as another output, and no output
// directory holds an input or another output (empty paths are not given and are skipped). Two
// paths are one file when std::filesystem::equivalent says so (both exist), else when their
// absolute, normalised paths (symbolic links resolved where they exist) are equal, so two
// outputs that do not exist yet are caught too. Throws std::runtime_error naming the output's
// flag, the path and what else it is, e.g. "--junit: gi.json is also the gains file being
// validated (an input): refusing to overwrite it".
void CheckOutputsApart(const std::vector<CommandPath>& inputs, const std::vector<CommandPath>& outputs);

}  // namespace pneumo::apps
