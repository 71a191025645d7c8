// Checks of inputs against each other, made where they enter a command, before any work.
#pragma once

#include <string>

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

}  // namespace pneumo::apps
