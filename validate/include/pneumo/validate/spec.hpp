// The pass rule of a validation (`pneumo.spec/1` JSON) and its verdict.
//
//   {
//     "schema": "pneumo.spec/1",
//     "description": "what this spec is for",
//     "sliding_band_m_s": 0.01,                       // optional: |s| band of the 2-sliding metrics
//     "rules": [                                      // a run passes when it meets every rule
//       { "name": "max_tracking_error", "metric": "max_error_m", "max": 0.003,
//         "why": "optional: a sentence for the report" },
//       { "name": "...", "metric": "sliding_fraction", "min": 0.9 }
//     ],
//     "verdict": {                                    // all optional (defaults shown)
//       "max_failed_runs": 0,                         // failing runs allowed
//       "max_failure_probability": 0.01,              // on the Clopper-Pearson upper bound
//       "confidence": 0.95,                           // of that one-sided bound
//       "fail_on_counterexample": true                // a worst-case point that breaks a rule fails
//     }
//   }
//
// `metric` is a MetricTable() name; a rule has "max", "min" or both (inclusive). Unknown keys are
// errors (a typo never silently loosens a rule). The verdict passes when the failing runs are at
// most max_failed_runs, the upper bound on the failure probability is at most
// max_failure_probability, and (when asked) the worst-case search found no counterexample.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumo/validate/closed_loop.hpp"
#include "pneumo/validate/monte_carlo.hpp"

namespace pneumo::validate {

inline constexpr const char* kSpecSchema = "pneumo.spec/1";

struct Rule {
  std::string name;
  std::string metric;
  std::optional<double> min;
  std::optional<double> max;
  std::string why;
};

struct Spec {
  std::string description;
  std::vector<Rule> rules;
  double sliding_band_m_s{0.01};
  std::size_t max_failed_runs{0};
  double max_failure_probability{0.01};
  double confidence{0.95};
  bool fail_on_counterexample{true};
};

// `name` is the file name in messages: FormatError "NAME: /rules/2/max: expected a number".
Spec SpecFromJson(const nlohmann::json& j, const std::string& name);
nlohmann::json ToJson(const Spec& spec);
Spec ReadSpec(const std::string& path);
// The default spec, the same as data/spec_default.json (a test checks they agree): max error
// 3 mm, steady state 0.1 mm, RMS du 0.5 V, saturation 5 % of samples, no end stop.
Spec DefaultSpec();

// The value of the rule's metric for a run and whether it meets the rule.
double RuleValue(const Rule& rule, const RunResult& run);
bool Meets(const Rule& rule, double value);
bool Passes(const Spec& spec, const RunResult& run);
// Names of the rules the run breaks.
std::vector<std::string> BrokenRules(const Spec& spec, const RunResult& run);

// How far a value is from breaking a rule, in units of its limit: value / max for a max rule,
// min / value for a min rule (the larger of the two for both); > 1 breaks it, <= 1 meets it.
// A limit of 0 (e.g. "end_stop_touched <= 0") has no scale: 0 when met, 2 when broken.
// Non-finite values are +infinity. This is the quantity tune minimizes over scenarios.
double RuleExcess(const Rule& rule, double value);
struct WorstExcess {
  double excess{};           // max over the spec's rules (0 for a spec without rules)
  std::size_t rule_index{};  // the rule that binds
};
WorstExcess WorstRuleExcess(const Spec& spec, const RunResult& run);

struct RuleOutcome {
  Rule rule;
  std::size_t failures{};
  double worst_value{};          // the value farthest on the wrong side (or the max/min seen)
  std::size_t worst_index{};     // its sample index
};

struct Verdict {
  bool pass{};
  std::size_t runs{};
  std::size_t failures{};                  // runs that break at least one rule
  double failure_probability_upper{};      // Clopper-Pearson, one-sided, at spec.confidence
  std::vector<RuleOutcome> rules;
  std::vector<std::size_t> failing_indices;  // the first 50, ascending
  bool counterexample{};                   // the worst-case search broke a rule
  std::vector<std::string> reasons;        // why it failed, one sentence each (empty on pass)
};

// `counterexample`: the worst-case search found a point in the box that breaks a rule.
Verdict Judge(const Spec& spec, const std::vector<RunRecord>& runs, bool counterexample = false);

}  // namespace pneumo::validate
