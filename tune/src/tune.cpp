// Tune: NLopt over the log-scaled gains against the scenario set, grown by the falsifier.
#include "pneumo/tune/tune.hpp"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "pneumo/model/errors.hpp"
#include "pneumo/validate/falsify.hpp"
#include "pneumo/validate/monte_carlo.hpp"

namespace pneumo::tune {
namespace {

using X = std::array<double, 3>;  // ln alpha_m, ln(alpha_M / alpha_m), ln lambda

X ToX(const model::ControllerSettings& g) {
  return {std::log(g.alpha_m), std::log(g.alpha_M / g.alpha_m), std::log(g.lambda_per_s)};
}

model::ControllerSettings FromX(const model::ControllerSettings& base, const double* x) {
  model::ControllerSettings g = base;
  g.alpha_m = std::exp(x[0]);
  g.alpha_M = g.alpha_m * std::exp(x[1]);
  g.lambda_per_s = std::exp(x[2]);
  return g;
}

X Clamp(const X& x, const X& lo, const X& hi) {
  X c;
  for (std::size_t i = 0; i < 3; ++i) c[i] = std::clamp(x[i], lo[i], hi[i]);
  return c;
}

// The search state shared by the NLopt callbacks of one tuning.
struct Search {
  const validate::Scenario* base;
  const TuneOptions* options;
  const std::vector<validate::Sample>* set;
  nlopt_opt current{nullptr};
  std::size_t simulations{0};
  std::size_t evaluations{0};
  bool budget_spent{false};
  bool has_best{false};            // best_x was evaluated on the set as it is now
  double best{INFINITY};
  X best_x{};
  Evaluation best_eval;
  std::size_t best_set_size{};     // the set only grows: its size says whether best is current

  double Run(const double* x) {
    // NLopt starts a local search at the incumbent: its value on this very set is known.
    if (has_best && best_set_size == set->size() && std::equal(x, x + 3, best_x.begin()))
      return std::min(best, 1e6);
    if (simulations + set->size() > options->budget) {
      budget_spent = true;
      if (current) nlopt_force_stop(current);
      return has_best ? std::min(best, 1e6) : 1e6;
    }
    const model::ControllerSettings g = FromX(base->gains.controller, x);
    const Evaluation e = Evaluate(*base, g, *set, options->spec, options->threads, options->distribution);
    simulations += set->size();
    ++evaluations;
    // The first evaluation is the incumbent whatever its value (+inf for a non-finite metric).
    if (!has_best || e.objective < best) {
      has_best = true;
      best = e.objective;
      std::copy(x, x + 3, best_x.begin());
      best_eval = e;
      best_set_size = set->size();
    }
    return std::min(e.objective, 1e6);  // a NaN metric is +inf: the optimizer needs a number
  }
};

double Objective(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
  return static_cast<Search*>(data)->Run(x);
}

void Optimize(nlopt_algorithm algorithm, Search* search, X x0, const X& lo, const X& hi,
              std::size_t evaluations) {
  if (evaluations == 0 || search->budget_spent) return;
  nlopt_opt opt = nlopt_create(algorithm, 3);
  PNEUMO_CHECK(opt != nullptr);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, Objective, search);
  nlopt_set_maxeval(opt, static_cast<int>(evaluations));
  if (algorithm == NLOPT_LN_SBPLX) {
    // Steps of ~20 % in each gain; stop when the gains move by less than 0.5 %.
    const X step{0.2, 0.2, 0.2};
    nlopt_set_initial_step(opt, step.data());
    nlopt_set_xtol_abs1(opt, 5e-3);
  }
  search->current = opt;
  double value = 0.0;
  // A negative status (the forced stop at the end of the budget, a roundoff stop) still leaves
  // the best point in `search`; invalid arguments are our bug.
  const nlopt_result status = nlopt_optimize(opt, x0.data(), &value);
  PNEUMO_CHECK(status != NLOPT_INVALID_ARGS);
  search->current = nullptr;
  nlopt_destroy(opt);
}

void Say(const TuneOptions& o, const char* format, auto... args) {
  if (!o.progress) return;
  char line[400];
  std::snprintf(line, sizeof line, format, args...);
  o.progress(line);
}

}  // namespace

std::vector<validate::Sample> WithNoiseDraws(const std::vector<validate::Sample>& plants,
                                             std::size_t draws, std::uint64_t seed) {
  std::vector<validate::Sample> out = plants;
  for (std::size_t d = 1; d < draws; ++d)
    for (std::size_t i = 0; i < plants.size(); ++i) {
      validate::Sample s = plants[i];
      s.sensor_seed = validate::SampleSeed(validate::SampleSeed(seed, d), i);
      out.push_back(s);
    }
  return out;
}

Falsified Falsify(const validate::Scenario& base, const model::ControllerSettings& gains,
                   const std::vector<validate::Sample>& set, double set_objective,
                   const TuneOptions& options, std::size_t round, std::size_t budget) {
  Falsified out;
  validate::Scenario current = base;
  current.gains.controller = gains;
  current.gains.certificate = nullptr;
  current.gains.validation = nullptr;
  current.metrics.sliding_band_m_s = options.spec.sliding_band_m_s;
  validate::MonteCarloOptions mc;
  mc.threads = std::max(1, options.threads);
  mc.distribution = options.distribution;
  std::vector<validate::Sample> batch;
  if (options.falsify_batch > 0) {
    const validate::SamplePlan plan(base.box, {options.falsify_batch,
                                               validate::SampleSeed(options.seed, 0x66616c73 + round),
                                               validate::SamplingMethod::kLatinHypercube, false});
    for (std::size_t i = 1; i < plan.size(); ++i) batch.push_back(plan.At(i));
  }
  std::vector<validate::RunRecord> runs = validate::RunSamples(current, set, mc).runs;
  const auto score = [&options](const validate::RunResult& run) {
    return validate::WorstRuleExcess(options.spec, run).excess;
  };
  // Noise replicates: every run of the set again under fresh sensor seeds. A plant can pass on
  // one noise draw and break the spec on another (where a stuck carriage rests within its
  // stiction band follows the noise); the validation meets other draws than the set holds.
  std::vector<validate::Sample> replicas;
  if (options.noise_draws > 0) {
    replicas = WithNoiseDraws(set, options.noise_draws + 1, validate::SampleSeed(options.seed, 0x6e6f6973 + round));
    replicas.erase(replicas.begin(), replicas.begin() + std::ptrdiff_t(set.size()));  // the set's own draws
  }
  const std::vector<validate::RunRecord> batch_runs = validate::RunSamples(current, batch, mc).runs;
  const std::vector<validate::RunRecord> replica_runs = validate::RunSamples(current, replicas, mc).runs;
  out.batch = batch_runs.size();
  out.replicates = replica_runs.size();
  std::vector<double> replica_scores;  // scored once: counted here, joined below
  replica_scores.reserve(replica_runs.size());
  for (const validate::RunRecord& run : replica_runs) {
    const double e = score(run.result);
    replica_scores.push_back(e);
    out.replicates_breaking += e > 1.0 ? 1 : 0;
    out.replicate_score = std::max(out.replicate_score, e);
  }
  runs.insert(runs.end(), batch_runs.begin(), batch_runs.end());
  // The search starts from the set's and the batch's runs only: from a replicate it would search
  // that draw's plant neighbourhood under one fixed noise, which the joins below already cover.
  out.simulations = set.size() + batch_runs.size() + replica_runs.size();
  if (runs.empty()) return out;
  validate::FalsifyOptions fo;
  fo.budget = std::min(options.falsify_budget, std::max<std::size_t>(1, budget - std::min(budget, out.simulations)));
  fo.seed = options.seed + round;
  fo.score = score;
  fo.threads = mc.threads;
  fo.distribution = options.distribution;
  const validate::FalsifyResult w = validate::FindWorstCase(current, runs, options.spec, fo);
  out.simulations += w.simulations;
  out.searched = w.simulations;
  // What joins the set: the batch's worst run and the search's point, when each breaks the
  // spec and is worse than the set already knows.
  const auto joins = [&](double excess) { return excess > 1.0 && excess > set_objective * (1.0 + 1e-9); };
  std::size_t worst_batch = 0;
  for (std::size_t i = 1; i < batch_runs.size(); ++i)
    if (score(batch_runs[i].result) > score(batch_runs[worst_batch].result)) worst_batch = i;
  const double batch_score = batch_runs.empty() ? -INFINITY : score(batch_runs[worst_batch].result);
  if (joins(batch_score)) out.added.push_back(batch_runs[worst_batch].sample);
  // The search starts from the worst run: only a point beyond it is new.
  if (joins(w.score) && w.score > batch_score) {
    validate::Sample s;
    s.kind = validate::SampleKind::kRandom;
    s.perturbation = w.worst;
    s.sensor_seed = w.sensor_seed;
    out.added.push_back(s);
  }
  // The noise replicates that break the spec beyond the set's J, worst first (plant and draw).
  std::vector<std::pair<double, std::size_t>> breaking;
  for (std::size_t i = 0; i < replica_runs.size(); ++i)
    if (joins(replica_scores[i])) breaking.emplace_back(replica_scores[i], i);
  std::stable_sort(breaking.begin(), breaking.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; k < breaking.size() && k < options.noise_joins; ++k) {
    out.added.push_back(replica_runs[breaking[k].second].sample);
    ++out.replicates_added;
  }
  out.score = std::max(w.score, batch_score);
  out.point = w.score >= batch_score ? w.worst : batch_runs[worst_batch].sample.perturbation;
  return out;
}

TuneResult Tune(const validate::Scenario& base_in, const TuneOptions& options) {
  const GainBounds& b = options.bounds;
  if (options.spec.rules.empty()) throw std::invalid_argument("tune: the spec has no rules");
  if (!(0 < b.alpha_m_min && b.alpha_m_min < b.alpha_m_max && 1 < b.ratio_min &&
        b.ratio_min < b.ratio_max && 0 < b.lambda_min_per_s && b.lambda_min_per_s < b.lambda_max_per_s))
    throw std::invalid_argument("tune: gain bounds must satisfy 0 < min < max and alpha_M / alpha_m > 1");
  if (options.threads < 1) throw std::invalid_argument("tune: threads must be >= 1");
  if (options.max_rounds < 1 || (options.global_evaluations < 1 && !options.start))
    throw std::invalid_argument("tune: needs at least one round and a global search or a start");
  if (options.noise_joins > 0 && options.noise_draws == 0)
    throw std::invalid_argument("tune: noise_joins needs noise_draws > 0 (the draws that join come from them)");
  const auto started = std::chrono::steady_clock::now();

  validate::Scenario base = base_in;
  base.gains.certificate = nullptr;  // the law copies the gains per worker: keep them small
  base.gains.validation = nullptr;
  base.metrics.sliding_band_m_s = options.spec.sliding_band_m_s;
  const X lo{std::log(b.alpha_m_min), std::log(b.ratio_min), std::log(b.lambda_min_per_s)};
  const X hi{std::log(b.alpha_m_max), std::log(b.ratio_max), std::log(b.lambda_max_per_s)};

  TuneResult out;
  // Sensor seeds of their own: the validation that follows (seed `options.seed`) meets other
  // noise than the gains were tuned on, even at the corners.
  out.scenarios = WithNoiseDraws(InitialScenarios(base.box, options.lhs_scenarios,
                                                  validate::SampleSeed(options.seed, 0x74756e65)),
                                 std::max<std::size_t>(1, options.noise_draws_per_plant),
                                 validate::SampleSeed(options.seed, 0x64726177));
  Search search{.base = &base, .options = &options, .set = &out.scenarios, .current = nullptr,
                .simulations = 0, .evaluations = 0, .budget_spent = false, .best = INFINITY,
                .best_x = {}, .best_eval = {}};

  if (options.start) {
    // The start evaluated as given (not through exp(log(.)), which moves it by an ulp), so that
    // start_objective is its exact J; it becomes the incumbent when it lies inside the search box.
    model::ControllerSettings g = *options.start;
    g.sample_time_s = base.gains.controller.sample_time_s;
    g.u_max_V = base.gains.controller.u_max_V;
    const Evaluation e = Evaluate(base, g, out.scenarios, options.spec, options.threads, options.distribution);
    search.simulations += out.scenarios.size();
    ++search.evaluations;
    out.start_objective = e.objective;
    const X x = ToX(g);
    if (x == Clamp(x, lo, hi)) {
      search.has_best = true;
      search.best = e.objective, search.best_x = x, search.best_eval = e;
      search.best_set_size = out.scenarios.size();
    }
    Say(options, "start alpha_m %.4g, alpha_M %.4g, lambda %.4g: J = %.4g over %zu scenarios",
        g.alpha_m, g.alpha_M, g.lambda_per_s, e.objective, out.scenarios.size());
  }
  std::size_t round_index = 0;
  for (; round_index < options.max_rounds && !search.budget_spent; ++round_index) {
    const std::size_t before = search.simulations;
    // Scenarios were added: the incumbent's value on the grown set is what the new round beats.
    if (round_index > 0) {
      const X incumbent = search.best_x;
      const double previous = search.best;
      search.has_best = false;
      search.Run(incumbent.data());
      if (!search.has_best) {  // no budget left to re-evaluate it
        search.has_best = true, search.best = previous;
        break;
      }
    } else {
      const X center{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
      Optimize(NLOPT_GN_DIRECT_L, &search, search.has_best ? search.best_x : center, lo, hi,
               options.global_evaluations);
    }
    if (!search.has_best) break;  // not one evaluation fitted the budget
    Optimize(NLOPT_LN_SBPLX, &search, search.best_x, lo, hi, options.local_evaluations);

    Round r;
    r.gains = FromX(base.gains.controller, search.best_x.data());
    r.objective = search.best;
    r.scenarios = out.scenarios.size();
    Say(options, "round %zu: alpha_m %.4g, alpha_M %.4g, lambda %.4g: J = %.4g over %zu scenarios "
        "(binding: %s)", round_index + 1, r.gains.alpha_m, r.gains.alpha_M, r.gains.lambda_per_s,
        r.objective, r.scenarios, options.spec.rules[search.best_eval.binding_rule].name.c_str());

    // The falsifier: the worst point of the whole box for these gains. Fresh plants each round
    // (a Latin-hypercube batch with sensor seeds of its own), then the NLopt worst-case search
    // from the worst runs of the set and the batch.
    const std::size_t left = options.budget - std::min(options.budget, search.simulations);
    const std::size_t replicates = out.scenarios.size() * options.noise_draws;
    if (left < out.scenarios.size() + options.falsify_batch + replicates + 1) {
      search.budget_spent = true;
      r.simulations = search.simulations - before;
      out.rounds.push_back(r);
      break;
    }
    const Falsified f = Falsify(base, r.gains, out.scenarios, r.objective, options, round_index, left);
    search.simulations += f.simulations;
    r.falsifier_score = f.score;
    r.falsifier_point = f.point;
    const std::vector<validate::Sample>& found = f.added;
    r.added = !found.empty();
    r.simulations = search.simulations - before;
    const bool plant_added = f.added.size() > f.replicates_added;
    Say(options, "round %zu: falsifier, %zu fresh plants and %zu searched over the whole box: worst J = %.4g%s",
        round_index + 1, f.batch, f.searched, r.falsifier_score,
        plant_added ? " (breaks the spec: added to the scenarios)" : " (no violation beyond the set's)");
    if (f.replicates > 0) {
      char joined[48] = "measured, not added";
      if (options.noise_joins > 0) std::snprintf(joined, sizeof joined, "%zu worst added", f.replicates_added);
      Say(options, "round %zu: the set under %zu fresh sensor seeds per run: worst J = %.4g, %zu of "
          "%zu runs break the spec (%s)", round_index + 1, options.noise_draws, f.replicate_score,
          f.replicates_breaking, f.replicates, joined);
    }
    r.replicate_score = f.replicate_score;
    r.replicates = f.replicates;
    r.replicates_breaking = f.replicates_breaking;
    r.replicates_added = f.replicates_added;
    out.rounds.push_back(r);
    if (!r.added) {
      out.stop_reason = options.noise_joins > 0
                            ? "the falsifier found no point of the box, and no noise draw, worse "
                              "than the scenario set and the spec"
                            : "the falsifier found no point of the box worse than the scenario set "
                              "and the spec";
      break;
    }
    // A found plant joins under its own draw and fresh ones, as every plant of the set.
    const std::vector<validate::Sample> joining = WithNoiseDraws(
        found, std::max<std::size_t>(1, options.noise_draws_per_plant),
        validate::SampleSeed(options.seed, 0x64726177 + round_index + 1));
    for (validate::Sample s : joining) {
      s.index = out.scenarios.size();
      out.scenarios.push_back(s);
    }
  }
  if (out.stop_reason.empty())
    out.stop_reason = search.budget_spent ? "the simulation budget is spent"
                                          : "the falsifier still breaks the spec after the last round";
  if (!search.has_best)
    throw std::invalid_argument("tune: the budget does not allow one evaluation of " +
                                std::to_string(out.scenarios.size()) + " scenarios");
  out.gains = FromX(base.gains.controller, search.best_x.data());
  // The objective on the final set (the last scenario may have been added after the search).
  out.final = Evaluate(base, out.gains, out.scenarios, options.spec, options.threads, options.distribution);
  out.simulations = search.simulations + out.scenarios.size();
  out.evaluations = search.evaluations + 1;
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

}  // namespace pneumo::tune
