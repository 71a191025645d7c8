#include "pneumo/validate/falsify.hpp"

#include <nlopt.h>

#include <algorithm>
#include <numeric>

#include "parallel_tasks.hpp"
#include "pneumo/model/errors.hpp"
#include "run_codec.hpp"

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

// One chain of the search: from `z0` (known score `known`, or none), a global then a local search.
struct Chain {
  Factors best_z{};
  double best{-1.0};
  RunResult best_result;
  std::size_t simulations{0};
};

Chain RunChain(const Scenario& scenario, const std::function<double(const RunResult&)>& score,
               std::uint64_t sensor_seed, std::uint64_t nlopt_seed, std::size_t budget, Factors z0,
               const RunResult* known) {
  model::TwistingLaw law(scenario.gains);
  ClosedLoopSimulator simulator(scenario.trajectory, scenario.metrics);
  Search search{.scenario = &scenario, .sensor_seed = sensor_seed, .budget = budget, .law = &law,
                .simulator = &simulator, .score = &score, .current = nullptr, .simulations = 0,
                .best = -1.0, .best_z = z0, .best_result = {}};
  // The Monte Carlo's point is known without a simulation only with its own sensor seed.
  if (known != nullptr) search.best = score(*known), search.best_result = *known;
  nlopt_srand(nlopt_seed);  // NLopt's generator is per thread: this chain's alone
  const std::size_t global = budget * 6 / 10;
  // Population: NLopt's default 10 (n + 1) = 80, fewer when the budget is small.
  const std::size_t population = std::clamp<std::size_t>(global / 4, kFactorCount + 1, 10 * (kFactorCount + 1));
  if (global > population) Optimize(NLOPT_GN_CRS2_LM, &search, z0, global, population);
  Optimize(NLOPT_LN_SBPLX, &search, search.best_z, budget - std::min(budget, search.simulations), 0);
  return {search.best_z, search.best, search.best_result, search.simulations};
}

std::string Encode(const Chain& c) {
  std::string out;
  for (double z : c.best_z) detail::Put<double>(&out, z);
  detail::Put<double>(&out, c.best);
  detail::Put<std::uint64_t>(&out, c.simulations);
  detail::PutRunResult(&out, c.best_result);
  return out;
}

Chain Decode(const std::string& bytes) {
  detail::Reader in(bytes);
  Chain c;
  for (double& z : c.best_z) z = in.Get<double>();
  c.best = in.Get<double>();
  c.simulations = in.Count();
  c.best_result = detail::GetRunResult(&in);
  return c;
}

}  // namespace

FalsifyResult FindWorstCase(const Scenario& scenario, const std::vector<RunRecord>& runs,
                            const Spec& spec, const FalsifyOptions& options) {
  PNEUMO_THROW_UNLESS(!runs.empty() && options.budget >= 1, "FindWorstCase: needs runs and a budget");
  PNEUMO_THROW_UNLESS(options.threads >= 1, "FindWorstCase: threads must be >= 1");
  const std::function<double(const RunResult&)> score =
      options.score ? options.score : [](const RunResult& r) { return r.metrics.max_error_m; };
  std::vector<std::size_t> order(runs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return score(runs[a].result) > score(runs[b].result);
  });
  order.resize(std::min({std::max<std::size_t>(options.starts, 1), order.size(), options.budget}));

  FalsifyResult out;
  out.method = "NLopt GN_CRS2_LM then LN_SBPLX, " + std::to_string(order.size()) + " chains";
  const RunRecord& first = runs[order.front()];
  out.sensor_seed = first.sample.sensor_seed;
  out.start_max_error_m = first.result.metrics.max_error_m;
  out.start_score = score(first.result);
  for (std::size_t i : order) out.start_indices.push_back(runs[i].sample.index);

  // Chain k gets an equal share of the budget (the first ones one more) and seed + k: the
  // chains are independent, so they run on any threads and processes with the same result.
  const std::size_t n = order.size();
  const auto chain = [&](std::size_t k) {
    const std::size_t budget = options.budget / n + (k < options.budget % n ? 1 : 0);
    const RunRecord& start = runs[order[k]];
    return Encode(RunChain(scenario, score, out.sensor_seed, options.seed + k, budget,
                           ToUnit(scenario.box, start.sample.perturbation), k == 0 ? &first.result : nullptr));
  };
  const std::vector<std::string> chains = detail::RunTasks(n, options.threads, options.distribution, chain);
  Chain best;
  for (const std::string& bytes : chains) {
    const Chain c = Decode(bytes);
    out.simulations += c.simulations;
    if (c.best > best.best) best = c;  // ties: the lower chain
  }
  out.worst = FromUnit(scenario.box, best.best_z);
  out.result = best.best_result;
  out.score = best.best;
  out.broken_rules = BrokenRules(spec, out.result);
  return out;
}

}  // namespace pneumo::validate
