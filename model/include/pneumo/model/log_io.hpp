// Rig logs, `pneumo.log/1` (CSV, formats.md): metadata lines, one header with units, one row per
// sample. Values are converted to SI on reading; files are written in SI.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pneumo::model {

struct RigLog {
  // Every `# key: value` line after the schema line, in file order (known and unknown keys).
  std::vector<std::pair<std::string, std::string>> metadata;
  // The known keys, parsed (absent -> nullopt).
  std::optional<double> mass_kg, supply_pressure_Pa, exhaust_pressure_Pa, temperature_K,
      sample_time_s;
  std::optional<std::string> rig;

  // Required columns.
  std::vector<double> t_s, u_V, p_P_Pa, p_N_Pa, y_m;
  // Optional columns: empty when the file has none.
  std::vector<double> v_m_s, a_m_s2, y_ref_m;
  // Written after the known columns, "name[unit]" and one value per row; not read back (the
  // reader ignores columns it does not know).
  std::vector<std::pair<std::string, std::vector<double>>> extra_columns;

  // The file line of row 0 (rows are consecutive lines), for messages about row i: line
  // first_data_line + i. 0 when the log was not read from a file.
  int first_data_line{};

  std::size_t size() const { return t_s.size(); }
};

// Throws FormatError naming file, line and column: missing schema line or column, unknown unit,
// non-number, NaN/Inf (also after the unit's scaling), time not strictly increasing, pressure
// <= 0, empty data, and values beyond what a pneumatic axis can mean (model/limits.hpp:
// pressures above 100 bar, |u| above 1 kV, |y| above 5 m, a log longer than a day, metadata
// out of range such as a mass prior <= 0), and a median step between rows more than twice or
// less than half of `sample_time_s` when the file gives it (a t column in the wrong unit).
RigLog ReadLog(const std::string& path);
// Parses text already in memory; `name` is used in error messages.
RigLog ParseLog(const std::string& text, const std::string& name);

// Throws FormatError "NAME:LINE: column 'y': 5 m is outside the stroke of SOURCE, [-0.25, 0.25]
// m" unless every y and y_ref lies within [-stroke/2, +stroke/2] (formats.md), widened by 1 % of
// the stroke for a position sensor's noise at an end stop.
void CheckPositionsWithinStroke(const RigLog& log, const std::string& name, double stroke_m,
                                const std::string& stroke_source);

// Throws FormatError "NAME:LINE: column 'p_P': 2e6 Pa is above 1.5 x the supply of SOURCE" unless
// every pressure is at most 1.5 x `supply_Pa`: the model's flows vanish at the supply, so its
// pressures stay below it; half as much again is a wrong unit or a wrong rig, not noise.
void CheckPressuresWithinSupply(const RigLog& log, const std::string& name, double supply_Pa,
                                const std::string& supply_source);

// Writes t[s],u[V],p_P[Pa],p_N[Pa],y[m] plus the optional columns that are not empty, with enough
// digits to round-trip. Known metadata fields are written from the parsed values.
void WriteLog(const std::string& path, const RigLog& log);
std::string FormatLog(const RigLog& log);

}  // namespace pneumo::model
