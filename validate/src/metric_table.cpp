#include "pneumo/validate/metric_table.hpp"

#include <array>

namespace pneumo::validate {
namespace {

constexpr std::array<MetricInfo, 11> kTable = {{
    {"max_error_moves_m", "max |y - y_ref| while the reference moves",
     [](const RunResult& r) { return r.metrics.max_error_moves_m; }, 1e3, "mm"},
    {"max_error_m", "max |y - y_ref| over the whole run",
     [](const RunResult& r) { return r.metrics.max_error_m; }, 1e3, "mm"},
    {"steady_state_error_m", "worst hold's mean |y - y_ref| over its last 0.5 s",
     [](const RunResult& r) { return r.metrics.steady_state_error_m; }, 1e6, "um"},
    {"rms_error_m", "RMS of y - y_ref over the run",
     [](const RunResult& r) { return r.metrics.rms_error_m; }, 1e3, "mm"},
    {"du_rms_V", "chattering: RMS of u[k] - u[k-1]",
     [](const RunResult& r) { return r.metrics.du_rms_V; }, 1.0, "V"},
    {"u_total_variation_V_per_s", "chattering: total variation of u per second",
     [](const RunResult& r) { return r.metrics.u_total_variation_V_per_s; }, 1.0, "V/s"},
    {"vibration_rms_m_s", "chattering of the motion: RMS of v - v_ref above 10 Hz",
     [](const RunResult& r) { return r.metrics.vibration_rms_m_s; }, 1e3, "mm/s"},
    {"saturated_fraction", "fraction of samples where the law clipped u",
     [](const RunResult& r) { return r.metrics.saturated_fraction; }, 100.0, "%"},
    {"time_to_2sliding_s", "time from which |s| stays in the sliding band",
     [](const RunResult& r) { return r.metrics.time_to_2sliding_s; }, 1.0, "s"},
    {"sliding_fraction", "fraction of samples with |s| in the sliding band",
     [](const RunResult& r) { return r.metrics.sliding_fraction; }, 100.0, "%"},
    {"end_stop_touched", "1 when the carriage touched an end stop",
     [](const RunResult& r) { return r.stopped_at_end_stop ? 1.0 : 0.0; }, 1.0, ""},
}};

}  // namespace

std::span<const MetricInfo> MetricTable() { return kTable; }

std::optional<MetricInfo> FindMetric(std::string_view name) {
  for (const MetricInfo& m : kTable)
    if (m.name == name) return m;
  return std::nullopt;
}

}  // namespace pneumo::validate
