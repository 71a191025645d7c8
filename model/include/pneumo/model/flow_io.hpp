// Flow-bench measurements, `pneumo.flow/1` (CSV, formats.md): mass flow into a chamber held at
// pressure p for valve input u; positive qm enters the chamber.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pneumo::model {

struct FlowMeasurements {
  std::vector<std::pair<std::string, std::string>> metadata;
  std::optional<double> supply_pressure_Pa, exhaust_pressure_Pa, temperature_K;
  std::vector<double> u_V, p_Pa, qm_kg_per_s;
  std::size_t size() const { return u_V.size(); }
};

// Accepted units: u `V`; p `Pa`, `kPa`, `bar`, `MPa`; qm `kg/s`, `g/s`.
FlowMeasurements ReadFlow(const std::string& path);
FlowMeasurements ParseFlow(const std::string& text, const std::string& name);
void WriteFlow(const std::string& path, const FlowMeasurements& flow);
std::string FormatFlow(const FlowMeasurements& flow);

}  // namespace pneumo::model
