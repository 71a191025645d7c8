#include "pneumo/model/flow_io.hpp"

#include "csv_table.hpp"
#include "pneumo/model/atomic_file.hpp"

namespace pneumo::model {
namespace {

using detail::ColumnCheck;
using detail::CsvColumnSpec;
using detail::Presence;

constexpr std::string_view kSchema = "pneumo.flow/1";

enum Column : std::size_t { kU, kP, kQm, kColumnCount };

constexpr CsvColumnSpec kColumns[kColumnCount] = {
    {"u", detail::kVoltageUnits},
    {"p", detail::kPressureUnits, Presence::kRequired, ColumnCheck::kPositivePressure},
    {"qm", detail::kMassFlowUnits},
};

}  // namespace

FlowMeasurements ParseFlow(const std::string& text, const std::string& name) {
  detail::CsvTable table = detail::ParseCsvTable(text, name, kSchema, kColumns);
  FlowMeasurements flow;
  flow.supply_pressure_Pa = detail::MetadataNumber(table, "supply_pressure_Pa", name);
  flow.exhaust_pressure_Pa = detail::MetadataNumber(table, "exhaust_pressure_Pa", name);
  flow.temperature_K = detail::MetadataNumber(table, "temperature_K", name);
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
