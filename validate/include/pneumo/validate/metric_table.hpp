// The per-run metrics as a table of named columns, so that aggregates, the spec, JSON, JUnit and
// the report all speak of a metric by the same name (its `Metrics` member name, SI unit suffix).
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "pneumo/validate/closed_loop.hpp"

namespace pneumo::validate {

struct MetricInfo {
  std::string_view name;          // e.g. "max_error_m": the key in JSON and in spec rules
  std::string_view description;   // one line for people
  double (*value)(const RunResult&);
  double display_scale;           // value * display_scale is shown in display_unit
  std::string_view display_unit;  // "mm", "um", "V", "%", "s"
};

// Every metric, in a fixed order: the Metrics members, then "end_stop_touched" (0 or 1).
std::span<const MetricInfo> MetricTable();

// The entry named `name`, or nullopt.
std::optional<MetricInfo> FindMetric(std::string_view name);

}  // namespace pneumo::validate
