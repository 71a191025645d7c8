// Gains that work: alpha_m, alpha_M, lambda chosen by robust simulation against the spec.
//
// The objective of gains g over a scenario set S (plants of the box, each with a fixed sensor
// seed: common random numbers, so J is a deterministic function of g) is
//     J(g) = max over S, max over the spec's rules of RuleExcess(rule, value)   (spec.hpp)
// i.e. the worst normalized spec excess: J <= 1 means every scenario meets every rule, and the
// smaller J, the larger the margin on the rule that binds.
//
// The search (NLopt, derivative-free) runs on log-scaled variables
//     x = (ln alpha_m, ln(alpha_M / alpha_m), ln lambda),  alpha_M / alpha_m > 1,
// a global DIRECT-L search in the first round, then a local Subplex from the best point.
// S starts as the nominal, the box's 2^7 corners and Latin-hypercube samples. Cutting planes:
// after each inner search the falsifier looks over the whole box for the worst points of the
// current gains: a batch of fresh Latin-hypercube plants (sensor seeds of their own), then
// validate's worst-case search (NLopt) from the worst runs, scoring a run by its worst excess.
// The batch's worst plant and the search's point each join S when worse than both the spec
// (excess > 1) and the set (excess > J), and the search goes on. Tuning stops when the falsifier finds no such point within its budget, after
// max_rounds, or when the simulation budget is spent. Each falsifier round also reruns every run
// of S under fresh sensor seeds and reports how many break the spec: J is over S's own draws, and
// where a stuck carriage rests follows the noise. With noise_joins, the worst of those draws join
// S as well, so that the search meets the noise the validation will. noise_draws_per_plant
// > 1 puts each plant in S under that many seeds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pneumo/model/gains.hpp"
#include "pneumo/validate/distribution.hpp"
#include "pneumo/validate/sampling.hpp"
#include "pneumo/validate/scenario.hpp"
#include "pneumo/validate/spec.hpp"
#include "pneumo/validate/validation.hpp"

namespace pneumo::tune {

// The search box of the gains (alpha in m/s^3, lambda in 1/s).
struct GainBounds {
  double alpha_m_min{1.0}, alpha_m_max{400.0};
  double ratio_min{1.1}, ratio_max{12.0};  // alpha_M / alpha_m
  double lambda_min_per_s{2.0}, lambda_max_per_s{100.0};
};

struct TuneOptions {
  validate::Spec spec;
  GainBounds bounds;
  std::size_t lhs_scenarios{24};       // Latin-hypercube points of the initial set
  std::uint64_t seed{1};               // scenarios' sensor seeds and the falsifier's NLopt seed
  int threads{1};
  // Every plant of the set runs under this many sensor seeds (its own and fresh ones): where a
  // stuck carriage rests within its stiction band follows the noise, and gains tuned on one draw
  // per plant meet heavier tails on the validation's draws (README, tune). The cost is linear.
  std::size_t noise_draws_per_plant{1};
  std::size_t budget{60000};           // closed-loop simulations of the search and falsifier
  std::size_t global_evaluations{120};  // gain sets tried by the global search (first round)
  std::size_t local_evaluations{50};   // gain sets tried by each local search
  std::size_t falsify_batch{256};      // fresh Latin-hypercube plants of each falsifier round
  std::size_t falsify_budget{600};     // simulations of each falsifier round's NLopt search
  // Each falsifier round also reruns every run of the set under noise_draws fresh sensor seeds
  // (0: none): how often the spec breaks on other noise than the set's. The worst noise_joins of
  // those that break the spec and are worse than the set's J join the set (plant and draw), as
  // the falsifier's plants do (with noise_draws_per_plant K > 1, each with K - 1 fresh draws of
  // its plant): cutting planes in the noise too. 0 (the default for now: README, tune): measured
  // only.
  std::size_t noise_draws{4};
  std::size_t noise_joins{0};
  std::size_t max_rounds{4};
  // Evaluated first; the incumbent (where a local search may start) when inside the bounds.
  std::optional<model::ControllerSettings> start;
  std::function<void(const std::string&)> progress;  // one line per event; may be empty
  // The processes that share every batch of runs (validate/distribution.hpp), null: this one.
  // Each process runs the same search on the gathered results: the same tuning as one process.
  const validate::Distribution* distribution{nullptr};
};

// The worst point of a scenario set for some gains.
struct Evaluation {
  double objective{};          // J: worst normalized excess (the optimizer sees it capped at 1e6)
  std::size_t worst_scenario{};  // position in the set
  std::size_t binding_rule{};  // index in the spec's rules
  validate::RunResult worst_run;
};

struct Round {
  model::ControllerSettings gains;  // best of this round's search
  double objective{};               // on the set as it was in this round
  std::size_t scenarios{};          // size of that set
  double falsifier_score{};         // worst excess the falsifier found over the whole box
  model::Perturbation falsifier_point;
  bool added{};                     // a plant or a noise draw joined the set
  std::size_t replicates{}, replicates_breaking{};  // the falsifier's noise replicates
  std::size_t replicates_added{};                   // of those, joined the set
  double replicate_score{};
  std::size_t simulations{};        // of this round (search and falsifier)
};

struct TuneResult {
  model::ControllerSettings gains;     // the tuned gains (sample time, u_max as the base's)
  Evaluation final;                    // on the final scenario set
  std::vector<validate::Sample> scenarios;  // the final set
  std::vector<Round> rounds;
  std::size_t simulations{};
  std::size_t evaluations{};           // gain sets evaluated
  std::optional<double> start_objective;  // J of options.start on the initial set
  std::string stop_reason;
  double wall_time_s{};
};

// The nominal, the 2^7 corners and `lhs` Latin-hypercube points of `box`: validate's SamplePlan
// for (`seed`, `lhs` random runs). Tune passes a seed derived from its own, so that the final
// validation meets other sensor noise than the gains were tuned on.
std::vector<validate::Sample> InitialScenarios(const model::UncertaintyBox& box, std::size_t lhs,
                                               std::uint64_t seed);

// `plants` with each plant `draws` times: first under its own sensor seed, then under seeds
// derived from (`seed`, draw, position); draw-major, so that the first plants.size() are `plants`.
std::vector<validate::Sample> WithNoiseDraws(const std::vector<validate::Sample>& plants,
                                             std::size_t draws, std::uint64_t seed);

// J of `gains` over `set` (base.gains supplies the nominal model and the sample time).
Evaluation Evaluate(const validate::Scenario& base, const model::ControllerSettings& gains,
                    const std::vector<validate::Sample>& set, const validate::Spec& spec,
                    int threads, const validate::Distribution* distribution = nullptr);

// One falsifier round for `gains` against `set` (whose J is `set_objective`): the fresh batch and
// the NLopt search, within `budget` simulations (the search gets at least one). `added` holds
// the plants that join the set, in order: the batch's worst, the search's point, then the worst
// breaking noise replicates (at most options.noise_joins, worst first).
struct Falsified {
  std::vector<validate::Sample> added;
  double score{};               // the worst excess found over the whole box
  model::Perturbation point;    // where
  std::size_t batch{}, searched{}, simulations{};
  std::size_t replicates{}, replicates_breaking{};  // noise replicates run, and breaking the spec
  std::size_t replicates_added{};                   // of those, in `added`
  double replicate_score{};                         // their worst excess
};
Falsified Falsify(const validate::Scenario& base, const model::ControllerSettings& gains,
                  const std::vector<validate::Sample>& set, double set_objective,
                  const TuneOptions& options, std::size_t round, std::size_t budget);

// Throws std::invalid_argument for unusable options (empty spec, bounds out of order).
TuneResult Tune(const validate::Scenario& base, const TuneOptions& options);

}  // namespace pneumo::tune

namespace pneumo::tune {

// When gains fail over the whole box: the largest fraction rho of it (bisection to `tolerance`)
// on which validate::Validate passes, 0 when not even the nominal passes. `scenario.box` is the
// whole box; each trial validates over ScaledBox(box, rho) with `options`.
struct PassingFraction {
  double box_fraction{};
  std::size_t validations{};
};
PassingFraction LargestPassingFraction(const validate::Scenario& scenario,
                                       const validate::Spec& spec,
                                       const validate::ValidationOptions& options,
                                       double tolerance = 0.02);

}  // namespace pneumo::tune
