// Worst-case search: the plant in the box with the largest score, by default the max tracking
// error (tune scores a run by its worst normalized spec excess, spec.hpp's WorstRuleExcess).
//
// Over the unit cube of the 7 factors (sampling.hpp), with the sensor noise frozen at the seed of
// the Monte Carlo's worst sample so that the objective is a deterministic function, `starts`
// independent chains, one from each of the Monte Carlo's worst samples, each with an equal share
// of the budget and NLopt seed `seed + k`:
//   1. a global search (NLopt GN_CRS2_LM, controlled random search with local mutation, whose
//      initial population contains the chain's start), for 60 % of its share;
//   2. a local refinement (NLopt LN_SBPLX, bounded) from the chain's best point, for the rest.
// The chains run on the threads and processes given (each chain is sequential: up to `starts`
// cores are used) with the same result on any of them. The budget counts closed-loop
// simulations; the best point over every chain is reported (ties: the lower chain).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pneumo/validate/distribution.hpp"
#include "pneumo/validate/monte_carlo.hpp"
#include "pneumo/validate/scenario.hpp"
#include "pneumo/validate/spec.hpp"

namespace pneumo::validate {

struct FalsifyOptions {
  std::size_t budget{200};     // closed-loop simulations, >= 1
  std::size_t starts{4};       // chains, from this many of the Monte Carlo's worst samples
  std::uint64_t seed{1};       // NLopt's random numbers
  // What is maximized; empty: the max tracking error. Starts are the runs with the largest score.
  std::function<double(const RunResult&)> score;
  int threads{1};                                 // >= 1, for the chains
  const Distribution* distribution{nullptr};      // null: this process runs every chain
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
