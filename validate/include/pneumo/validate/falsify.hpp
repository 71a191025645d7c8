// Worst-case search: the plant in the box with the largest score, by default the max tracking
// error (tune scores a run by its worst normalized spec excess, spec.hpp's WorstRuleExcess).
//
// Over the unit cube of the 7 factors (sampling.hpp), with the sensor noise frozen at the seed of
// the Monte Carlo's worst sample so that the objective is a deterministic function:
//   1. a global search (NLopt GN_CRS2_LM, controlled random search with local mutation, whose
//      initial population contains the start point) from the Monte Carlo's worst sample, for
//      60 % of the budget;
//   2. local refinements (NLopt LN_SBPLX, bounded) from the best point so far and from the next
//      worst Monte Carlo samples, sharing the rest of the budget.
// The budget counts closed-loop simulations; the best point over every simulation is reported.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pneumo/validate/monte_carlo.hpp"
#include "pneumo/validate/scenario.hpp"
#include "pneumo/validate/spec.hpp"

namespace pneumo::validate {

struct FalsifyOptions {
  std::size_t budget{200};     // closed-loop simulations, >= 1
  std::size_t starts{3};       // Monte Carlo worst samples used as starts
  std::uint64_t seed{1};       // NLopt's random numbers
  // What is maximized; empty: the max tracking error. Starts are the runs with the largest score.
  std::function<double(const RunResult&)> score;
};

struct FalsifyResult {
  std::size_t simulations{};
  model::Perturbation worst;        // the point found
  RunResult result;                 // its run
  std::uint64_t sensor_seed{};      // the noise it was evaluated with
  std::vector<std::size_t> start_indices;  // Monte Carlo samples it started from
  double start_max_error_m{};       // the best Monte Carlo sample's max error
  double start_score{};             // its score, and the score of the point found:
  double score{};
  std::vector<std::string> broken_rules;   // of the spec, at the point found
  std::string method;
};

// `runs`: the Monte Carlo's runs (non-empty). Throws what a run throws.
FalsifyResult FindWorstCase(const Scenario& scenario, const std::vector<RunRecord>& runs,
                            const Spec& spec, const FalsifyOptions& options);

}  // namespace pneumo::validate
