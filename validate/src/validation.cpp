#include "pneumo/validate/validation.hpp"

#include "pneumo/model/errors.hpp"

namespace pneumo::validate {

ValidationResult Validate(Scenario scenario, const Spec& spec, const ValidationOptions& options) {
  scenario.metrics.sliding_band_m_s = spec.sliding_band_m_s;
  SamplePlan plan(scenario.box, options.sampling);
  MonteCarloOptions mc;
  mc.threads = options.threads;
  mc.keep_traces_below = options.keep_traces_below;
  mc.progress = options.progress;
  mc.distribution = options.distribution;
  MonteCarloResult monte_carlo = RunMonteCarlo(scenario, plan, mc);
  return Conclude(std::move(scenario), std::move(plan), std::move(monte_carlo), spec, options);
}

ValidationResult Conclude(Scenario scenario, SamplePlan plan, MonteCarloResult monte_carlo,
                          const Spec& spec, const ValidationOptions& options) {
  PNEUMO_THROW_UNLESS(monte_carlo.runs.size() == plan.size(), "Conclude: a run per sample of the plan");
  Aggregates aggregates = Aggregate(monte_carlo.runs, options.worst_count);
  std::optional<FalsifyResult> worst_case;
  if (options.falsify_budget > 0) {
    FalsifyOptions f;
    f.budget = options.falsify_budget;
    f.threads = options.threads;
    f.distribution = options.distribution;
    f.seed = options.sampling.seed;
    worst_case = FindWorstCase(scenario, monte_carlo.runs, spec, f);
  }
  Verdict verdict = Judge(spec, monte_carlo.runs, worst_case && !worst_case->broken_rules.empty());
  return {std::move(scenario), std::move(plan),      std::move(monte_carlo),
          std::move(aggregates), std::move(verdict), std::move(worst_case)};
}

}  // namespace pneumo::validate
