// The tuning objective: the worst normalized spec excess of gains over a scenario set.
#include <algorithm>
#include <cmath>

#include "pneumo/tune/tune.hpp"
#include "pneumo/validate/monte_carlo.hpp"

namespace pneumo::tune {

std::vector<validate::Sample> InitialScenarios(const model::UncertaintyBox& box, std::size_t lhs,
                                               std::uint64_t seed) {
  const validate::SamplePlan plan(box, {lhs, seed, validate::SamplingMethod::kLatinHypercube, true});
  std::vector<validate::Sample> set;
  set.reserve(plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) set.push_back(plan.At(i));
  return set;
}

Evaluation Evaluate(const validate::Scenario& base, const model::ControllerSettings& gains,
                    const std::vector<validate::Sample>& set, const validate::Spec& spec,
                    int threads, const validate::Distribution* distribution) {
  validate::Scenario scenario = base;
  scenario.gains.controller = gains;
  validate::MonteCarloOptions options;
  options.threads = std::max(1, threads);
  options.distribution = distribution;
  const validate::MonteCarloResult mc = validate::RunSamples(scenario, set, options);
  Evaluation e;
  e.objective = -1.0;
  for (std::size_t i = 0; i < mc.runs.size(); ++i) {
    const validate::WorstExcess w = validate::WorstRuleExcess(spec, mc.runs[i].result);
    if (w.excess > e.objective) {
      e.objective = w.excess;
      e.worst_scenario = i;
      e.binding_rule = w.rule_index;
      e.worst_run = mc.runs[i].result;
    }
  }
  return e;
}

}  // namespace pneumo::tune
