// pneumo validate's shards: `--shard K/N -o PART.json` runs the samples i with i mod N == K and
// writes them as a pneumo.validate_part/1 file (validate/validation_part.hpp); `--merge PART.json
// ...` combines every part into the validation one process would have run: the same block,
// verdict, JUnit file and report (aggregated by sample index, not by arrival).
#pragma once

#include <cstddef>
#include <string>

#include <CLI/CLI.hpp>

#include "stage_commands.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/validate/scenario.hpp"
#include "pneumo/validate/spec.hpp"
#include "pneumo/validate/validation.hpp"

namespace pneumo::apps {

// Runs whose traces the report's envelopes use (the first samples, by index).
inline constexpr std::size_t kReportTraces = 2000;

// --shard, -o, --merge on the validate subcommand.
void AddShardOptions(CLI::App* cmd, ValidateArgs* args);

int RunValidateShard(const ValidateArgs& args, const validate::Scenario& scenario, const validate::Spec& spec,
                     const std::string& box_source, const std::string& trajectory_source);
int RunValidateMerge(const ValidateArgs& args, const model::Gains& gains);

// From validate_command.cpp, shared with the merge: the outputs checked before any work, and
// the summary printed and the report, JUnit file and validation block written (rank 0).
void CheckValidateOutputs(const ValidateArgs& args);
int ReportValidation(const ValidateArgs& args, const validate::ValidationResult& result, const validate::Spec& spec,
                     const std::string& box_source, const std::string& trajectory_source);

}  // namespace pneumo::apps
