// The `validation` block of a `pneumo.gains/1` file (formats.md: "what Monte Carlo showed"):
//
//   "validation": {
//     "tool": "pneumo validate 0.1.0", "plant": "model" | "rig",
//     "trajectory": { pneumo.trajectory/1 }, "sample_time_s": 0.004,
//     "box": { pneumo.box/1, as sampled }, "box_source": "certificate (box_fraction 1)" | ...,
//     "sampling": { "method": "lhs", "random_runs": 1000, "corners": 128, "nominal": 1 },
//     "runs": 1129, "seed": 1,
//     "spec": { pneumo.spec/1 },
//     "aggregates": { "<metric>": { "p50", "p95", "p99", "max", "max_index" }, ... },
//     "worst_runs": [ { "index", "kind", "sensor_seed", "factors": {...}, "mass_kg",
//                       "metrics": {...}, "broken_rules": [...] } ],
//     "verdict": { "pass", "failures", "failure_probability_upper", "confidence",
//                  "failing_indices", "reasons", "rules": [ { "name", "metric", "max"/"min",
//                  "failures", "worst_value", "worst_index" } ] },
//     "worst_case": null | { "method", "simulations", "started_from", "sensor_seed",
//                  "factors", "mass_kg", "metrics", "broken_rules" },
//     "binds": { "sha256", "covers", "controller" }  (model/binding.hpp: the gains it ran)
//   }
// model/validation_block.hpp reads it back (the fields that say what was run and what came out).
// Metric values are SI (their names carry the unit). A sample is replayed with
// `pneumo validate GAINS --replay INDEX` and the same runs, seed, sampling, plant and box.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "pneumo/validate/spec.hpp"
#include "pneumo/validate/validation.hpp"

namespace pneumo::validate {

nlohmann::json RunToJson(const Scenario& scenario, const Spec& spec, const RunRecord& run);
nlohmann::json MetricsJson(const RunResult& run);
nlohmann::json FactorsJson(const model::Perturbation& p);

nlohmann::json ValidationBlock(const ValidationResult& result, const Spec& spec,
                               const std::string& box_source);

// Rewrites the gains file at `path` with `block` as its "validation" (replacing an old one),
// every other key as it was, atomically. Throws (naming the file) when it is not a gains file.
void WriteValidationIntoGains(const std::string& path, const nlohmann::json& block);

}  // namespace pneumo::validate
