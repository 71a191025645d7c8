// The writing half of csv_table.hpp: shortest round-trip numbers, metadata, header and rows.
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "csv_table.hpp"
#include "pneumo/model/errors.hpp"

namespace pneumo::model::detail {

void AppendDouble(std::string* out, double value) {
  // Shortest round-trip text; plain notation for the magnitudes of a rig log ("700000", not
  // "7e+05"), scientific only where plain would be long.
  char buffer[64];
  const double magnitude = std::fabs(value);
  const bool plain = magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15);
  const auto [ptr, ec] =
      plain ? std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed)
            : std::to_chars(buffer, buffer + sizeof buffer, value);
  PNEUMO_CHECK(ec == std::errc());
  out->append(buffer, ptr);
}

std::string FormatDouble(double value) {
  std::string out;
  AppendDouble(&out, value);
  return out;
}

std::optional<std::string> FormatIfPresent(const std::optional<double>& value) {
  if (!value) return std::nullopt;
  return FormatDouble(*value);
}

std::string FormatCsvTable(
    std::string_view schema,
    const std::vector<std::pair<std::string, std::optional<std::string>>>& known,
    const std::vector<std::pair<std::string, std::string>>& metadata,
    const std::vector<CsvOutputColumn>& columns) {
  PNEUMO_CHECK(!columns.empty());
  const std::size_t rows = columns.front().values->size();
  for (const CsvOutputColumn& c : columns) {
    PNEUMO_THROW_UNLESS(c.values->size() == rows,
                        "FormatCsvTable: column '" + c.header + "' has another length");
  }
  const auto check_text = [](const std::string& s) {
    PNEUMO_THROW_UNLESS(s.find_first_of("\r\n") == std::string::npos,
                        "FormatCsvTable: metadata must fit on one line");
  };

  std::string out;
  out.reserve(256 + rows * columns.size() * 24);
  out += "# ";
  out += schema;
  out += '\n';
  const auto append_meta = [&](const std::string& key, const std::string& value) {
    check_text(key);
    check_text(value);
    out += "# " + key + ": " + value + "\n";
  };
  for (const auto& [key, value] : known) {
    if (value) append_meta(key, *value);
  }
  for (const auto& [key, value] : metadata) {
    bool is_known = false;
    for (const auto& k : known) is_known = is_known || k.first == key;
    if (!is_known) append_meta(key, value);
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c > 0) out += ',';
    out += columns[c].header;
  }
  out += '\n';
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) out += ',';
      AppendDouble(&out, (*columns[c].values)[r]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace pneumo::model::detail
