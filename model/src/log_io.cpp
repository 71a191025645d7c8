#include "pneumo/model/log_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "csv_table.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/limits.hpp"

namespace pneumo::model {
namespace {

using detail::ColumnCheck;
using detail::CsvColumnSpec;
using detail::Presence;

constexpr std::string_view kSchema = "pneumo.log/1";

enum Column : std::size_t { kT, kU, kPP, kPN, kY, kV, kA, kYRef, kColumnCount };

using namespace limits;
constexpr std::string_view kVoltageWhy = "valve inputs up to 1 kV";
constexpr std::string_view kPositionWhy = "half the longest stroke, 10 m";
constexpr CsvColumnSpec kColumns[kColumnCount] = {
    {"t", detail::kTimeUnits, Presence::kRequired, ColumnCheck::kStrictlyIncreasing},
    {"u", detail::kVoltageUnits, Presence::kRequired, ColumnCheck::kNone, kMaxVoltageV, kVoltageWhy},
    {"p_P", detail::kPressureUnits, Presence::kRequired, ColumnCheck::kPositivePressure,
     kMaxPressurePa, kPressureWhy},
    {"p_N", detail::kPressureUnits, Presence::kRequired, ColumnCheck::kPositivePressure,
     kMaxPressurePa, kPressureWhy},
    {"y", detail::kPositionUnits, Presence::kRequired, ColumnCheck::kNone, kMaxStrokeM / 2,
     kPositionWhy},
    {"v", detail::kVelocityUnits, Presence::kOptional, ColumnCheck::kNone, kMaxVelocityMS,
     "100 m/s: a pneumatic carriage runs below 2 m/s"},
    {"a", detail::kAccelerationUnits, Presence::kOptional, ColumnCheck::kNone, kMaxAccelerationMS2,
     "1e5 m/s^2"},
    {"y_ref", detail::kPositionUnits, Presence::kOptional, ColumnCheck::kNone, kMaxStrokeM / 2,
     kPositionWhy},
};

// formats.md: rows need not be evenly spaced, but the nominal step is sample_time_s. A median
// step more than twice or less than half of it is a t column in the wrong unit (seconds under
// t[ms] make rows 1000 times too close), not jitter or dropped rows.
void CheckMedianStep(const RigLog& log, const detail::CsvTable& table, const std::string& name) {
  if (!log.sample_time_s || log.size() < 2) return;
  std::vector<double> steps(log.size() - 1);
  for (std::size_t i = 0; i + 1 < log.size(); ++i) steps[i] = log.t_s[i + 1] - log.t_s[i];
  const std::size_t middle = steps.size() / 2;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(middle), steps.end());
  double median_s = steps[middle];
  if (steps.size() % 2 == 0) {
    const double below = *std::max_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(middle));
    median_s = 0.5 * (below + median_s);
  }
  const double ts = *log.sample_time_s;
  if (median_s <= 2.0 * ts && median_s >= 0.5 * ts) return;
  char median[32];
  std::snprintf(median, sizeof median, "%.4g", median_s);  // differences carry rounding: 4.000000000000097e-06
  throw FormatError(Location(name, table.header_line, "t") + ": the median step between rows is " +
                    median + " s (t in " + table.units[kT] + "), but sample_time_s is " +
                    detail::FormatDouble(ts) + " s: more than a factor of 2 " +
                    (median_s > ts ? "longer" : "shorter") + "; is the t column's unit right?");
}

}  // namespace

RigLog ParseLog(const std::string& text, const std::string& name) {
  detail::CsvTable table = detail::ParseCsvTable(text, name, kSchema, kColumns);
  RigLog log;
  log.rig = detail::MetadataString(table, "rig", name);
  constexpr bool kOpen = true;
  log.mass_kg = detail::MetadataInRange(table, "mass_kg", name, 0.0, kMaxMassKg, kOpen,
                                        "a mass on the carriage, up to 10 t");
  log.supply_pressure_Pa = detail::MetadataInRange(table, "supply_pressure_Pa", name, 0.0,
                                                   kMaxPressurePa, kOpen, kPressureWhy);
  log.exhaust_pressure_Pa = detail::MetadataInRange(table, "exhaust_pressure_Pa", name, 0.0,
                                                    kMaxPressurePa, kOpen, kPressureWhy);
  log.temperature_K = detail::MetadataInRange(table, "temperature_K", name, 0.0, kMaxTemperatureK,
                                              kOpen, "a working machine's air");
  log.sample_time_s = detail::MetadataInRange(table, "sample_time_s", name, kMinLogSampleTimeS,
                                              kMaxSampleTimeS, !kOpen, "10 us to 1 s");
  log.first_data_line = table.first_data_line;
  log.metadata = detail::MetadataPairs(table);
  log.t_s = std::move(table.columns[kT]);
  log.u_V = std::move(table.columns[kU]);
  log.p_P_Pa = std::move(table.columns[kPP]);
  log.p_N_Pa = std::move(table.columns[kPN]);
  log.y_m = std::move(table.columns[kY]);
  log.v_m_s = std::move(table.columns[kV]);
  log.a_m_s2 = std::move(table.columns[kA]);
  log.y_ref_m = std::move(table.columns[kYRef]);
  const double duration_s = log.t_s.back() - log.t_s.front();
  if (!(duration_s <= kMaxTimeS)) {
    throw FormatError(Location(name, log.first_data_line + static_cast<int>(log.size()) - 1, "t") +
                      ": the log lasts " + detail::FormatDouble(duration_s) +
                      " s, more than a day (86400 s): a wrong time unit?");
  }
  CheckMedianStep(log, table, name);
  return log;
}

void CheckPositionsWithinStroke(const RigLog& log, const std::string& name, double stroke_m,
                                const std::string& stroke_source) {
  const double half = 0.5 * stroke_m, slack = 0.01 * stroke_m;
  const auto check = [&](const std::vector<double>& column, const char* column_name) {
    for (std::size_t i = 0; i < column.size(); ++i) {
      if (std::abs(column[i]) <= half + slack) continue;
      const int line = log.first_data_line > 0 ? log.first_data_line + static_cast<int>(i) : 0;
      throw FormatError(Location(name, line, column_name) + ": " + detail::FormatDouble(column[i]) +
                        " m is outside the stroke of " + stroke_source + ", [" +
                        detail::FormatDouble(-half) + ", " + detail::FormatDouble(half) +
                        "] m (formats.md: y from the middle of the stroke)");
    }
  };
  check(log.y_m, "y");
  check(log.y_ref_m, "y_ref");
}

void CheckPressuresWithinSupply(const RigLog& log, const std::string& name, double supply_Pa,
                                const std::string& supply_source) {
  const double limit = 1.5 * supply_Pa;
  const auto check = [&](const std::vector<double>& column, const char* column_name) {
    for (std::size_t i = 0; i < column.size(); ++i) {
      if (column[i] <= limit) continue;
      const int line = log.first_data_line > 0 ? log.first_data_line + static_cast<int>(i) : 0;
      throw FormatError(Location(name, line, column_name) + ": " + detail::FormatDouble(column[i]) +
                        " Pa is above 1.5 x the supply pressure of " + supply_source + " (" +
                        detail::FormatDouble(supply_Pa) +
                        " Pa): the model's pressures stay below the supply");
    }
  };
  check(log.p_P_Pa, "p_P");
  check(log.p_N_Pa, "p_N");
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
