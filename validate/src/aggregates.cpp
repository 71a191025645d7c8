#include "pneumo/validate/aggregates.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "pneumo/validate/metric_table.hpp"

namespace pneumo::validate {

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(p, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Aggregates Aggregate(const std::vector<RunRecord>& runs, std::size_t worst_count) {
  Aggregates a;
  a.runs = runs.size();
  std::vector<double> values(runs.size());
  for (const MetricInfo& info : MetricTable()) {
    MetricSummary s;
    s.name = std::string(info.name);
    for (std::size_t i = 0; i < runs.size(); ++i) values[i] = info.value(runs[i].result);
    if (!values.empty()) {
      const auto it = std::max_element(values.begin(), values.end());
      s.max = *it;
      s.max_index = runs[static_cast<std::size_t>(it - values.begin())].sample.index;
      s.p50 = Percentile(values, 0.50);
      s.p95 = Percentile(values, 0.95);
      s.p99 = Percentile(values, 0.99);
    }
    a.metrics.push_back(s);
  }
  std::vector<std::size_t> order(runs.size());
  std::iota(order.begin(), order.end(), 0);
  // Stable on ties (by position), so the list is the same for any thread count.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return runs[x].result.metrics.max_error_m > runs[y].result.metrics.max_error_m;
  });
  order.resize(std::min(worst_count, order.size()));
  for (std::size_t i : order) a.worst_by_error.push_back(runs[i].sample.index);
  return a;
}

const MetricSummary& SummaryOf(const Aggregates& aggregates, const std::string& name) {
  for (const MetricSummary& s : aggregates.metrics)
    if (s.name == name) return s;
  throw std::out_of_range("no metric named \"" + name + "\"");
}

}  // namespace pneumo::validate
