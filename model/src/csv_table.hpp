// Private: the CSV layout shared by `pneumo.log/1` and `pneumo.flow/1` (formats.md). A schema
// line, `# key: value` metadata, one `name[unit]` header, then rows of numbers. The readers of
// log_io.cpp and flow_io.cpp only describe their columns; the parsing and checks live here once.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pneumo::model::detail {

// A unit a column may be given in: value_SI = value * multiply / divide (one of them is 1, so
// "12.5 mm" becomes exactly 12.5 / 1000 rather than 12.5 * 0.001).
struct CsvUnit {
  std::string_view name;
  double multiply{1.0};
  double divide{1.0};
};

inline constexpr CsvUnit kTimeUnits[] = {{"s"}, {"ms", 1.0, 1e3}};
inline constexpr CsvUnit kVoltageUnits[] = {{"V"}};
inline constexpr CsvUnit kPressureUnits[] = {{"Pa"}, {"kPa", 1e3}, {"bar", 1e5}, {"MPa", 1e6}};
inline constexpr CsvUnit kPositionUnits[] = {{"m"}, {"mm", 1.0, 1e3}};
inline constexpr CsvUnit kVelocityUnits[] = {{"m/s"}, {"mm/s", 1.0, 1e3}};
inline constexpr CsvUnit kAccelerationUnits[] = {{"m/s^2"}, {"mm/s^2", 1.0, 1e3}};
inline constexpr CsvUnit kMassFlowUnits[] = {{"kg/s"}, {"g/s", 1.0, 1e3}};

enum class ColumnCheck { kNone, kStrictlyIncreasing, kPositivePressure };
enum class Presence { kRequired, kOptional };

struct CsvColumnSpec {
  std::string_view name;
  std::span<const CsvUnit> units;
  Presence presence{Presence::kRequired};
  ColumnCheck check{ColumnCheck::kNone};
  // |value| in SI (after the unit's scaling) must not exceed this; `why` says what the bound is.
  double max_abs{1.0e300};
  std::string_view why{};
};

struct CsvMetadataLine {
  std::string key;
  std::string value;
  int line{};
};

struct CsvTable {
  std::vector<CsvMetadataLine> metadata;     // file order
  std::vector<std::vector<double>> columns;  // one per spec, SI; empty for an absent optional
  std::vector<std::string> units;            // one per spec, as the header gives it; "" if absent
  int header_line{};                         // file line of the header
  int first_data_line{};                     // file line of row 0 (rows are consecutive lines)
};

// Throws FormatError "NAME:LINE: column 'c': ..." on anything that is not exactly the format.
CsvTable ParseCsvTable(std::string_view text,
                       const std::string& name,
                       std::string_view schema,
                       std::span<const CsvColumnSpec> specs);

// The value of a known numeric key (nullopt when absent); throws FormatError naming the line and
// the key when it is not a finite number or when the key appears twice.
std::optional<double> MetadataNumber(const CsvTable& table,
                                     std::string_view key,
                                     const std::string& name);
// As MetadataNumber, and within [lower, upper] (lower excluded when `lower_open`); FormatError
// naming the line, the key, the range and `why` otherwise.
std::optional<double> MetadataInRange(const CsvTable& table, std::string_view key,
                                      const std::string& name, double lower, double upper,
                                      bool lower_open, std::string_view why);
std::optional<std::string> MetadataString(const CsvTable& table,
                                          std::string_view key,
                                          const std::string& name);
std::vector<std::pair<std::string, std::string>> MetadataPairs(const CsvTable& table);

// Shortest text that reads back to the same double.
void AppendDouble(std::string* out, double value);
std::string FormatDouble(double value);
std::optional<std::string> FormatIfPresent(const std::optional<double>& value);

struct CsvOutputColumn {
  std::string header;  // "p_P[Pa]"
  const std::vector<double>* values;
};

// `known` are written first (absent ones skipped), then the entries of `metadata` whose key is
// not one of `known`'s. Every column must have the same length (std::invalid_argument otherwise).
std::string FormatCsvTable(
    std::string_view schema,
    const std::vector<std::pair<std::string, std::optional<std::string>>>& known,
    const std::vector<std::pair<std::string, std::string>>& metadata,
    const std::vector<CsvOutputColumn>& columns);

}  // namespace pneumo::model::detail
