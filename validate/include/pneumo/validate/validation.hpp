// A whole validation as one library call: Monte Carlo over the box (nominal, corners, random
// samples), aggregates, the spec's verdict with its Clopper-Pearson bound, and optionally the
// worst-case search. `pneumo validate` is this plus files (validation_json, junit, report).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>

#include "pneumo/validate/aggregates.hpp"
#include "pneumo/validate/falsify.hpp"
#include "pneumo/validate/monte_carlo.hpp"
#include "pneumo/validate/sampling.hpp"
#include "pneumo/validate/scenario.hpp"
#include "pneumo/validate/spec.hpp"

namespace pneumo::validate {

struct ValidationOptions {
  SamplingOptions sampling;
  int threads{1};
  std::size_t falsify_budget{0};      // 0: no worst-case search
  std::size_t keep_traces_below{0};   // MonteCarloOptions::keep_traces_below (report envelopes)
  std::size_t worst_count{5};         // worst runs listed
  std::function<void(std::size_t, std::size_t)> progress;
  const Distribution* distribution{nullptr};  // MonteCarloOptions::distribution
};

struct ValidationResult {
  Scenario scenario;  // as run: its sliding band is the spec's
  SamplePlan plan;
  MonteCarloResult monte_carlo;
  Aggregates aggregates;
  Verdict verdict;
  std::optional<FalsifyResult> worst_case;
};

// Throws what a run throws. The scenario's metrics.sliding_band_m_s is replaced by the spec's.
ValidationResult Validate(Scenario scenario, const Spec& spec, const ValidationOptions& options);

// What Validate does once the runs are made (by one process, or merged from shards): the
// aggregates, the worst-case search when asked, the verdict. `scenario` as run (its sliding
// band the spec's); `monte_carlo.runs` every sample of `plan`, by index.
ValidationResult Conclude(Scenario scenario, SamplePlan plan, MonteCarloResult monte_carlo,
                          const Spec& spec, const ValidationOptions& options);

}  // namespace pneumo::validate
