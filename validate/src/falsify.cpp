#include "pneumo/validate/falsify.hpp"

#include <nlopt.h>

#include <algorithm>
#include <numeric>

#include "pneumo/model/errors.hpp"

namespace pneumo::validate {
namespace {

struct Search {
  const Scenario* scenario;
  std::uint64_t sensor_seed;
  std::size_t budget;
  model::TwistingLaw* law;
  ClosedLoopSimulator* simulator;
  const std::function<double(const RunResult&)>* score;
  nlopt_opt current{nullptr};
  std::size_t simulations{0};
  double best{-1.0};
  Factors best_z{};
  RunResult best_result;
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  auto* s = static_cast<Search*>(data);
  if (s->simulations >= s->budget) {  // the budget is spent across several optimizers
    nlopt_force_stop(s->current);
    return s->best;
  }
  Factors z{};
  std::copy(x, x + n, z.begin());
  const RunResult r = RunPoint(*s->scenario, FromUnit(s->scenario->box, z), s->sensor_seed,
                               s->simulator, s->law);
  ++s->simulations;
  const double value = (*s->score)(r);
  if (value > s->best) s->best = value, s->best_z = z, s->best_result = r;
  return value;
}

void Optimize(nlopt_algorithm algorithm, Search* search, Factors z0, std::size_t evaluations,
              std::size_t population) {
  if (evaluations == 0) return;
  nlopt_opt opt = nlopt_create(algorithm, kFactorCount);
  PNEUMO_CHECK(opt != nullptr);
  const std::vector<double> lower(kFactorCount, -1.0), upper(kFactorCount, 1.0);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  search->current = opt;
  nlopt_set_max_objective(opt, Objective, search);
  nlopt_set_maxeval(opt, static_cast<int>(evaluations));
  if (population > 0) nlopt_set_population(opt, static_cast<unsigned>(population));
  if (algorithm == NLOPT_LN_SBPLX) {
    const std::vector<double> step(kFactorCount, 0.25);
    nlopt_set_initial_step(opt, step.data());
    nlopt_set_xtol_abs1(opt, 1e-4);
  }
  double value = 0.0;
  // A status below zero (a forced stop at the end of the budget, a roundoff stop) still leaves
  // the best point in `search`; bad arguments are our bug.
  const nlopt_result status = nlopt_optimize(opt, z0.data(), &value);
  PNEUMO_CHECK(status != NLOPT_INVALID_ARGS);
  nlopt_destroy(opt);
}

}  // namespace

FalsifyResult FindWorstCase(const Scenario& scenario, const std::vector<RunRecord>& runs,
                            const Spec& spec, const FalsifyOptions& options) {
  PNEUMO_THROW_UNLESS(!runs.empty() && options.budget >= 1, "FindWorstCase: needs runs and a budget");
  const std::function<double(const RunResult&)> score =
      options.score ? options.score : [](const RunResult& r) { return r.metrics.max_error_m; };
  std::vector<std::size_t> order(runs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return score(runs[a].result) > score(runs[b].result);
  });
  order.resize(std::min(std::max<std::size_t>(options.starts, 1), order.size()));

  FalsifyResult out;
  out.method = "NLopt GN_CRS2_LM then LN_SBPLX";
  const RunRecord& first = runs[order.front()];
  out.sensor_seed = first.sample.sensor_seed;
  out.start_max_error_m = first.result.metrics.max_error_m;
  out.start_score = score(first.result);
  for (std::size_t i : order) out.start_indices.push_back(runs[i].sample.index);

  model::TwistingLaw law(scenario.gains);
  ClosedLoopSimulator simulator(scenario.trajectory, scenario.metrics);
  Search search{.scenario = &scenario, .sensor_seed = out.sensor_seed, .budget = options.budget,
                .law = &law, .simulator = &simulator, .score = &score, .current = nullptr, .simulations = 0,
                .best = -1.0, .best_z = {}, .best_result = {}};
  // The Monte Carlo's best point is known without a simulation only for its own seed: it is.
  search.best = out.start_score;
  search.best_z = ToUnit(scenario.box, first.sample.perturbation);
  search.best_result = first.result;

  nlopt_srand(options.seed);
  const std::size_t global = options.budget * 6 / 10;
  // Population: NLopt's default 10 (n + 1) = 80, fewer when the budget is small.
  const std::size_t population = std::clamp<std::size_t>(global / 4, kFactorCount + 1, 10 * (kFactorCount + 1));
  if (global > population) Optimize(NLOPT_GN_CRS2_LM, &search, search.best_z, global, population);
  std::vector<Factors> local_starts = {search.best_z};
  for (std::size_t k = 1; k < order.size(); ++k)
    local_starts.push_back(ToUnit(scenario.box, runs[order[k]].sample.perturbation));
  for (std::size_t k = 0; k < local_starts.size(); ++k) {
    const std::size_t left = options.budget - std::min(options.budget, search.simulations);
    Optimize(NLOPT_LN_SBPLX, &search, local_starts[k], left / (local_starts.size() - k), 0);
  }
  out.simulations = search.simulations;
  out.worst = FromUnit(scenario.box, search.best_z);
  out.result = search.best_result;
  out.score = search.best;
  out.broken_rules = BrokenRules(spec, out.result);
  return out;
}

}  // namespace pneumo::validate
