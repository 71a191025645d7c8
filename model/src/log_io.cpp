#include "pneumo/model/log_io.hpp"

#include "csv_table.hpp"
#include "pneumo/model/atomic_file.hpp"

namespace pneumo::model {
namespace {

using detail::ColumnCheck;
using detail::CsvColumnSpec;
using detail::Presence;

constexpr std::string_view kSchema = "pneumo.log/1";

enum Column : std::size_t { kT, kU, kPP, kPN, kY, kV, kA, kYRef, kColumnCount };

constexpr CsvColumnSpec kColumns[kColumnCount] = {
    {"t", detail::kTimeUnits, Presence::kRequired, ColumnCheck::kStrictlyIncreasing},
    {"u", detail::kVoltageUnits},
    {"p_P", detail::kPressureUnits, Presence::kRequired, ColumnCheck::kPositivePressure},
    {"p_N", detail::kPressureUnits, Presence::kRequired, ColumnCheck::kPositivePressure},
    {"y", detail::kPositionUnits},
    {"v", detail::kVelocityUnits, Presence::kOptional},
    {"a", detail::kAccelerationUnits, Presence::kOptional},
    {"y_ref", detail::kPositionUnits, Presence::kOptional},
};

}  // namespace

RigLog ParseLog(const std::string& text, const std::string& name) {
  detail::CsvTable table = detail::ParseCsvTable(text, name, kSchema, kColumns);
  RigLog log;
  log.rig = detail::MetadataString(table, "rig", name);
  log.mass_kg = detail::MetadataNumber(table, "mass_kg", name);
  log.supply_pressure_Pa = detail::MetadataNumber(table, "supply_pressure_Pa", name);
  log.exhaust_pressure_Pa = detail::MetadataNumber(table, "exhaust_pressure_Pa", name);
  log.temperature_K = detail::MetadataNumber(table, "temperature_K", name);
  log.sample_time_s = detail::MetadataNumber(table, "sample_time_s", name);
  log.metadata = detail::MetadataPairs(table);
  log.t_s = std::move(table.columns[kT]);
  log.u_V = std::move(table.columns[kU]);
  log.p_P_Pa = std::move(table.columns[kPP]);
  log.p_N_Pa = std::move(table.columns[kPN]);
  log.y_m = std::move(table.columns[kY]);
  log.v_m_s = std::move(table.columns[kV]);
  log.a_m_s2 = std::move(table.columns[kA]);
  log.y_ref_m = std::move(table.columns[kYRef]);
  return log;
}

RigLog ReadLog(const std::string& path) { return ParseLog(ReadWholeFile(path), path); }

std::string FormatLog(const RigLog& log) {
  std::vector<detail::CsvOutputColumn> columns = {
      {"t[s]", &log.t_s},
      {"u[V]", &log.u_V},
      {"p_P[Pa]", &log.p_P_Pa},
      {"p_N[Pa]", &log.p_N_Pa},
      {"y[m]", &log.y_m},
  };
  if (!log.v_m_s.empty()) columns.push_back({"v[m/s]", &log.v_m_s});
  if (!log.a_m_s2.empty()) columns.push_back({"a[m/s^2]", &log.a_m_s2});
  if (!log.y_ref_m.empty()) columns.push_back({"y_ref[m]", &log.y_ref_m});
  for (const auto& [header, values] : log.extra_columns) columns.push_back({header, &values});
  return detail::FormatCsvTable(
      kSchema,
      {{"rig", log.rig},
       {"mass_kg", detail::FormatIfPresent(log.mass_kg)},
       {"supply_pressure_Pa", detail::FormatIfPresent(log.supply_pressure_Pa)},
       {"exhaust_pressure_Pa", detail::FormatIfPresent(log.exhaust_pressure_Pa)},
       {"temperature_K", detail::FormatIfPresent(log.temperature_K)},
       {"sample_time_s", detail::FormatIfPresent(log.sample_time_s)}},
      log.metadata,
      columns);
}

void WriteLog(const std::string& path, const RigLog& log) {
  WriteFileAtomically(path, FormatLog(log));
}

}  // namespace pneumo::model
