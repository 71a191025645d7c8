#include "pneumo/model/flow_io.hpp"

#include "csv_table.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/limits.hpp"

namespace pneumo::model {
namespace {

using detail::ColumnCheck;
using detail::CsvColumnSpec;
using detail::Presence;

constexpr std::string_view kSchema = "pneumo.flow/1";

enum Column : std::size_t { kU, kP, kQm, kColumnCount };

constexpr CsvColumnSpec kColumns[kColumnCount] = {
    {"u", detail::kVoltageUnits, Presence::kRequired, ColumnCheck::kNone, limits::kMaxVoltageV,
     "valve inputs up to 1 kV"},
    {"p", detail::kPressureUnits, Presence::kRequired, ColumnCheck::kPositivePressure,
     limits::kMaxPressurePa, limits::kPressureWhy},
    {"qm", detail::kMassFlowUnits, Presence::kRequired, ColumnCheck::kNone, limits::kMaxFlowKgPerS,
     "1 kg/s, 120 times the paper rig's valve"},
};

}  // namespace

FlowMeasurements ParseFlow(const std::string& text, const std::string& name) {
  detail::CsvTable table = detail::ParseCsvTable(text, name, kSchema, kColumns);
  FlowMeasurements flow;
  constexpr bool kOpen = true;
  flow.supply_pressure_Pa = detail::MetadataInRange(table, "supply_pressure_Pa", name, 0.0,
                                                    limits::kMaxPressurePa, kOpen, limits::kPressureWhy);
  flow.exhaust_pressure_Pa = detail::MetadataInRange(table, "exhaust_pressure_Pa", name, 0.0,
                                                     limits::kMaxPressurePa, kOpen, limits::kPressureWhy);
  flow.temperature_K = detail::MetadataInRange(table, "temperature_K", name, 0.0,
                                               limits::kMaxTemperatureK, kOpen,
                                               "a working machine's air");
  flow.metadata = detail::MetadataPairs(table);
  flow.u_V = std::move(table.columns[kU]);
  flow.p_Pa = std::move(table.columns[kP]);
  flow.qm_kg_per_s = std::move(table.columns[kQm]);
  return flow;
}

FlowMeasurements ReadFlow(const std::string& path) { return ParseFlow(ReadWholeFile(path), path); }

std::string FormatFlow(const FlowMeasurements& flow) {
  return detail::FormatCsvTable(
      kSchema,
      {{"supply_pressure_Pa", detail::FormatIfPresent(flow.supply_pressure_Pa)},
       {"exhaust_pressure_Pa", detail::FormatIfPresent(flow.exhaust_pressure_Pa)},
       {"temperature_K", detail::FormatIfPresent(flow.temperature_K)}},
      flow.metadata,
      {{"u[V]", &flow.u_V}, {"p[Pa]", &flow.p_Pa}, {"qm[kg/s]", &flow.qm_kg_per_s}});
}

void WriteFlow(const std::string& path, const FlowMeasurements& flow) {
  WriteFileAtomically(path, FormatFlow(flow));
}

}  // namespace pneumo::model
