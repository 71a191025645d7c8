// Distributions of every metric over the runs of a Monte Carlo: p50, p95, p99, max (and the
// sample index at the max), plus the worst runs by max tracking error.
//
// Percentiles interpolate linearly between order statistics (the "type 7" rule of R and numpy):
// q_p = x_(h) with h = (n - 1) p, 0-based, between neighbours.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pneumo/validate/monte_carlo.hpp"

namespace pneumo::validate {

struct MetricSummary {
  std::string name;  // MetricTable() name
  double p50{}, p95{}, p99{}, max{};
  std::size_t max_index{};  // sample index of the max (the lowest index on ties)
};

struct Aggregates {
  std::size_t runs{};
  std::vector<MetricSummary> metrics;        // in MetricTable() order
  std::vector<std::size_t> worst_by_error;   // sample indices, largest max_error_m first
};

// p in [0, 1] of `values` (copied and sorted); 0 for an empty vector.
double Percentile(std::vector<double> values, double p);

Aggregates Aggregate(const std::vector<RunRecord>& runs, std::size_t worst_count = 5);

// The summary named `name`; throws std::out_of_range when absent.
const MetricSummary& SummaryOf(const Aggregates& aggregates, const std::string& name);

}  // namespace pneumo::validate
