// One shard's runs of a validation, `pneumo.validate_part/1` (JSON): what `pneumo validate GAINS
// --shard K/N -o PART.json` writes and `pneumo validate GAINS --merge PART.json ...` reads.
//
//   {
//     "schema": "pneumo.validate_part/1",
//     "tool": "pneumo validate 0.1.0",
//     "gains_file": "gains.json",                  (as given to the shard; for messages)
//     "shard": { "index": K, "count": N },          (the samples i with i mod N == K)
//     "setup": {                                    (identical in every part of one validation)
//       "binds": { model/binding.hpp: the gains' controller and model },
//       "plant": "model" | "rig", "rig": null | { pneumo.rig/1, for the rig plant },
//       "trajectory": { pneumo.trajectory/1 }, "trajectory_source": "...",
//       "box": { pneumo.box/1, as sampled }, "box_source": "...",
//       "spec": { pneumo.spec/1 },
//       "sampling": { "method", "random_runs", "corners", "nominal" }, "seed": S, "runs": R,
//       "model_max_step_s", "rig_max_step_s",
//       "metrics": { "steady_window_s", "sliding_band_m_s", "vibration_highpass_Hz" }
//     },
//     "threads": T, "wall_time_s": W,               (how this shard ran)
//     "columns": [ "index", "max_error_moves_m", ..., "samples", "stopped_at_end_stop" ],
//     "results": [ [ i, value, ... ], ... ]          (one row per sample, by index)
//   }
//
// Every double is written as the shortest decimal that reads back to the same bits (nlohmann's
// dump), a non-finite one as the string "nan", "inf" or "-inf": merged results are the ones the
// shards computed, bit for bit. A merge checks that the parts make exactly one validation: the
// same tool, setup and N, each K once, each part holding exactly its shard's samples, and the
// gains file's controller and model the ones the parts ran (the binding's SHA-256).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumo/model/gains.hpp"
#include "pneumo/validate/monte_carlo.hpp"
#include "pneumo/validate/sampling.hpp"
#include "pneumo/validate/scenario.hpp"
#include "pneumo/validate/spec.hpp"

namespace pneumo::validate {

inline constexpr const char* kPartSchema = "pneumo.validate_part/1";

// What every part of one validation shares (the "setup" object above).
nlohmann::json PartSetup(const Scenario& scenario, const Spec& spec, const SamplingOptions& sampling,
                         const std::string& box_source, const std::string& trajectory_source);

// The part file of `shard`'s runs (RunShard's result).
nlohmann::json PartToJson(const nlohmann::json& setup, const std::string& gains_file, const Shard& shard,
                          const MonteCarloResult& runs);

struct ValidationPart {
  std::string path;
  std::string tool;
  std::string gains_file;
  Shard shard;
  nlohmann::json setup;
  int threads{};
  double wall_time_s{};
  std::vector<std::size_t> indices;  // by row
  std::vector<RunResult> results;
};

// FormatError "PATH: /json/pointer: what" for anything but a part file this version writes.
ValidationPart ReadPart(const std::string& path);

// What the parts ran, for a merge: the scenario (with these gains, which must be the ones the
// parts ran), the spec and the sampling. FormatError naming the part and field otherwise.
struct PartsSetup {
  Scenario scenario;
  Spec spec;
  SamplingOptions sampling;
  std::string box_source, trajectory_source;
};
PartsSetup SetupOfParts(const std::vector<ValidationPart>& parts, const model::Gains& gains,
                        const std::string& gains_path);

// Every sample of `plan` at its index, from the parts (checked as above: none missing, none
// twice); threads: the parts' sum; wall time: the slowest part's.
MonteCarloResult MergeParts(const std::vector<ValidationPart>& parts, const SamplePlan& plan);

}  // namespace pneumo::validate
