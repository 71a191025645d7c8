#include "csv_table.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <unordered_map>

#include "pneumo/model/errors.hpp"

namespace pneumo::model::detail {
namespace {

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// Cuts `text` into lines, dropping the '\n' and a '\r' before it (CRLF files).
std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    auto end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    begin = end + 1;
  }
  return lines;
}

// For messages: the offending text, shortened so a binary file does not flood the terminal.
std::string Quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";  // appended piece by piece (GCC 12's false -Wrestrict on "x" + string)
  out += s.substr(0, kMax);
  if (s.size() > kMax) out += "...";
  return out + "'";
}

enum class NumberStatus { kOk, kNotANumber, kNotFinite };

// Whole-field parse: "1.5x" or "" is not a number; a leading '+' is accepted.
NumberStatus ParseNumber(std::string_view field, double* value) {
  if (field.size() > 1 && field.front() == '+' && field[1] != '-' && field[1] != '+') {
    field.remove_prefix(1);
  }
  if (field.empty()) return NumberStatus::kNotANumber;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, *value);
  if (ptr != end) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kNotFinite;
  if (ec != std::errc()) return NumberStatus::kNotANumber;
  return std::isfinite(*value) ? NumberStatus::kOk : NumberStatus::kNotFinite;
}

std::string UnitList(std::span<const CsvUnit> units) {
  std::string out;
  for (const CsvUnit& u : units) out += (out.empty() ? "" : ", ") + std::string(u.name);
  return out;
}

struct HeaderField {
  std::string name;
  std::string unit;
};

HeaderField ParseHeaderField(std::string_view field, const std::string& name, int line) {
  field = Trim(field);
  const auto open = field.find('[');
  if (open == std::string_view::npos || field.back() != ']') {
    throw FormatError(Location(name, line, std::string(field)) +
                      ": expected 'name[unit]' (every column states its unit)");
  }
  HeaderField out{std::string(Trim(field.substr(0, open))),
                  std::string(Trim(field.substr(open + 1, field.size() - open - 2)))};
  if (out.name.empty()) {
    throw FormatError(Location(name, line, "") + ": a column has no name: " + Quote(field));
  }
  return out;
}

// Where each spec's column sits in the file (-1: absent) and its unit.
struct ColumnBinding {
  int field{-1};
  CsvUnit unit;
};

std::vector<ColumnBinding> BindColumns(std::string_view header_line,
                                       const std::string& name,
                                       int line,
                                       std::span<const CsvColumnSpec> specs,
                                       std::size_t* field_count) {
  std::vector<HeaderField> fields;
  std::size_t begin = 0;
  while (true) {
    const auto comma = header_line.find(',', begin);
    fields.push_back(ParseHeaderField(header_line.substr(begin, comma - begin), name, line));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  // By name, not pairwise: a hostile header of 10^5 columns must not take 10^10 comparisons.
  std::unordered_map<std::string_view, std::size_t> first_field;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto [it, inserted] = first_field.emplace(fields[i].name, i);
    if (!inserted) {
      throw FormatError(Location(name, line, fields[i].name) + ": duplicate column (fields " +
                        std::to_string(it->second + 1) + " and " + std::to_string(i + 1) + ")");
    }
  }
  std::vector<ColumnBinding> bindings(specs.size());
  for (std::size_t s = 0; s < specs.size(); ++s) {
    const CsvColumnSpec& spec = specs[s];
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (fields[f].name != spec.name) continue;
      bool known = false;
      for (const CsvUnit& u : spec.units) {
        if (u.name == fields[f].unit) {
          bindings[s] = {static_cast<int>(f), u};
          known = true;
        }
      }
      if (!known) {
        throw FormatError(Location(name, line, fields[f].name) + ": unknown unit '" +
                          fields[f].unit + "' (accepted: " + UnitList(spec.units) + ")");
      }
    }
    if (bindings[s].field < 0 && spec.presence == Presence::kRequired) {
      throw FormatError(Location(name, line, std::string(spec.name)) + ": missing required column");
    }
  }
  *field_count = fields.size();
  return bindings;
}

void ParseMetadataLine(std::string_view line_text,
                       const std::string& name,
                       int line,
                       std::vector<CsvMetadataLine>* metadata) {
  const std::string_view body = Trim(line_text.substr(1));
  const auto colon = body.find(':');
  const std::string_view key = colon == std::string_view::npos ? "" : Trim(body.substr(0, colon));
  if (key.empty()) {
    throw FormatError(Location(name, line, "") +
                      ": expected a '# key: value' metadata line, found " + Quote(line_text));
  }
  metadata->push_back({std::string(key), std::string(Trim(body.substr(colon + 1))), line});
}

struct RowState {
  int previous_line{};  // for messages about a column that must increase
};

void ParseRow(std::string_view row,
              const std::string& name,
              int line,
              std::span<const CsvColumnSpec> specs,
              const std::vector<ColumnBinding>& bindings,
              std::size_t field_count,
              std::vector<std::string_view>* fields,
              RowState* state,
              CsvTable* table) {
  fields->clear();
  std::size_t begin = 0;
  while (true) {
    const auto comma = row.find(',', begin);
    fields->push_back(row.substr(begin, comma == std::string_view::npos ? comma : comma - begin));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  if (fields->size() != field_count) {
    throw FormatError(Location(name, line, "") + ": expected " + std::to_string(field_count) +
                      " fields as in the header, found " + std::to_string(fields->size()));
  }
  for (std::size_t s = 0; s < specs.size(); ++s) {
    const ColumnBinding& b = bindings[s];
    if (b.field < 0) continue;
    const std::string_view field = Trim((*fields)[static_cast<std::size_t>(b.field)]);
    double value = 0.0;
    switch (ParseNumber(field, &value)) {
      case NumberStatus::kOk:
        break;
      case NumberStatus::kNotANumber:
        throw FormatError(Location(name, line, std::string(specs[s].name)) +
                          ": expected a number, found " + Quote(field));
      case NumberStatus::kNotFinite:
        throw FormatError(Location(name, line, std::string(specs[s].name)) +
                          ": expected a finite number, found " + Quote(field));
    }
    value = value * b.unit.multiply / b.unit.divide;
    // Finite in the file may overflow in SI: 1e306 kPa is +inf Pa.
    if (!std::isfinite(value)) {
      throw FormatError(Location(name, line, std::string(specs[s].name)) +
                        ": expected a finite number, found " + Quote(field) + " " +
                        std::string(b.unit.name) + ", not finite in " +
                        std::string(specs[s].units[0].name));
    }
    if (std::abs(value) > specs[s].max_abs) {
      const std::string si_unit(specs[s].units[0].name);
      throw FormatError(Location(name, line, std::string(specs[s].name)) + ": " +
                        FormatDouble(value) + " " + si_unit + " is out of range: |" +
                        std::string(specs[s].name) + "| <= " + FormatDouble(specs[s].max_abs) +
                        " " + si_unit + " (" + std::string(specs[s].why) + ")");
    }
    std::vector<double>& column = table->columns[s];
    switch (specs[s].check) {
      case ColumnCheck::kNone:
        break;
      case ColumnCheck::kStrictlyIncreasing:
        // Values are compared in SI, the first unit of each list.
        if (!column.empty() && !(value > column.back())) {
          const std::string si_unit(specs[s].units[0].name);
          throw FormatError(Location(name, line, std::string(specs[s].name)) +
                            ": must strictly increase, found " + FormatDouble(value) + " " +
                            si_unit + " after " + FormatDouble(column.back()) + " " + si_unit +
                            " on line " + std::to_string(state->previous_line));
        }
        break;
      case ColumnCheck::kPositivePressure:
        if (!(value > 0.0)) {
          throw FormatError(Location(name, line, std::string(specs[s].name)) +
                            ": pressure must be > 0 (absolute), found " + Quote(field) + " " +
                            std::string(b.unit.name));
        }
        break;
    }
    column.push_back(value);
  }
  state->previous_line = line;
}

const CsvMetadataLine* FindUnique(const CsvTable& table,
                                  std::string_view key,
                                  const std::string& name) {
  const CsvMetadataLine* found = nullptr;
  for (const CsvMetadataLine& m : table.metadata) {
    if (m.key != key) continue;
    if (found != nullptr) {
      throw FormatError(Location(name, m.line, "") + ": metadata key '" + m.key +
                        "' given twice (first on line " + std::to_string(found->line) + ")");
    }
    found = &m;
  }
  return found;
}

}  // namespace

CsvTable ParseCsvTable(std::string_view text,
                       const std::string& name,
                       std::string_view schema,
                       std::span<const CsvColumnSpec> specs) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text.starts_with(kBom)) text.remove_prefix(kBom.size());
  const std::vector<std::string_view> lines = SplitLines(text);
  // A lone CR would be a line end to some tools and not to others (and a metadata value that
  // holds one cannot be written back).
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (lines[l].find('\r') != std::string_view::npos) {
      throw FormatError(Location(name, static_cast<int>(l + 1), "") +
                        ": a carriage return inside the line (lines end with LF or CRLF)");
    }
  }
  const std::string expected = "# " + std::string(schema);
  if (lines.empty() || Trim(lines[0]) != expected) {
    throw FormatError(Location(name, 1, "") + ": expected '" + expected +
                      "' on the first line, found " +
                      (lines.empty() ? std::string("an empty file") : Quote(lines[0])));
  }

  CsvTable table;
  table.columns.resize(specs.size());
  std::size_t i = 1;
  // Metadata; blank lines between it and the header are allowed.
  for (; i < lines.size(); ++i) {
    const std::string_view line = Trim(lines[i]);
    if (line.empty()) continue;
    if (line.front() != '#') break;
    ParseMetadataLine(line, name, static_cast<int>(i + 1), &table.metadata);
  }
  if (i == lines.size()) {
    throw FormatError(Location(name, static_cast<int>(i), "") +
                      ": no header line (expected 'name[unit],...' after the metadata)");
  }
  const int header_line = static_cast<int>(i + 1);
  std::size_t field_count = 0;
  const std::vector<ColumnBinding> bindings =
      BindColumns(lines[i], name, header_line, specs, &field_count);
  table.header_line = header_line;
  table.units.resize(specs.size());
  for (std::size_t s = 0; s < specs.size(); ++s)
    if (bindings[s].field >= 0) table.units[s] = std::string(bindings[s].unit.name);

  // Data rows; trailing blank lines are allowed, a blank line followed by data is not.
  std::size_t last = lines.size();
  while (last > i + 1 && Trim(lines[last - 1]).empty()) --last;
  if (last == i + 1) {
    throw FormatError(Location(name, header_line, "") + ": header but no data rows");
  }
  for (auto& column : table.columns) column.reserve(last - i - 1);
  table.first_data_line = static_cast<int>(i + 2);
  RowState state;
  std::vector<std::string_view> fields;
  fields.reserve(field_count);
  for (++i; i < last; ++i) {
    const int line = static_cast<int>(i + 1);
    if (Trim(lines[i]).empty()) {
      throw FormatError(Location(name, line, "") + ": blank line inside the data");
    }
    ParseRow(lines[i], name, line, specs, bindings, field_count, &fields, &state, &table);
  }
  return table;
}

std::optional<double> MetadataNumber(const CsvTable& table,
                                     std::string_view key,
                                     const std::string& name) {
  const CsvMetadataLine* m = FindUnique(table, key, name);
  if (m == nullptr) return std::nullopt;
  double value = 0.0;
  if (ParseNumber(m->value, &value) != NumberStatus::kOk) {
    throw FormatError(Location(name, m->line, "") + ": metadata key '" + m->key +
                      "': expected a finite number, found " + Quote(m->value));
  }
  return value;
}

std::optional<double> MetadataInRange(const CsvTable& table, std::string_view key,
                                      const std::string& name, double lower, double upper,
                                      bool lower_open, std::string_view why) {
  const std::optional<double> value = MetadataNumber(table, key, name);
  if (!value) return value;
  const bool ok = (lower_open ? *value > lower : *value >= lower) && *value <= upper;
  if (!ok) {
    const CsvMetadataLine* m = FindUnique(table, key, name);
    throw FormatError(Location(name, m->line, "") + ": metadata key '" + m->key + "': must be in " +
                      (lower_open ? "(" : "[") + FormatDouble(lower) + ", " + FormatDouble(upper) +
                      "], found " + Quote(m->value) + " (" + std::string(why) + ")");
  }
  return value;
}

std::optional<std::string> MetadataString(const CsvTable& table,
                                          std::string_view key,
                                          const std::string& name) {
  const CsvMetadataLine* m = FindUnique(table, key, name);
  if (m == nullptr) return std::nullopt;
  return m->value;
}

std::vector<std::pair<std::string, std::string>> MetadataPairs(const CsvTable& table) {
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(table.metadata.size());
  for (const CsvMetadataLine& m : table.metadata) out.emplace_back(m.key, m.value);
  return out;
}

}  // namespace pneumo::model::detail
