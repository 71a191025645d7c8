// Private: strict reading of JSON objects for json_io. Every accessor names the file and the JSON
// pointer of what it read, so errors read "FILE: /geometry/area_P_m2: missing required number".
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace pneumo::model::detail {

class JsonObject {
 public:
  // Throws FormatError unless `j` is an object.
  JsonObject(const nlohmann::json& j, const std::string& file, std::string pointer);

  bool Has(std::string_view key) const;
  // Required members; FormatError when missing, of the wrong type or out of range.
  JsonObject Object(std::string_view key) const;
  const nlohmann::json& Array(std::string_view key) const;  // non-empty array
  std::string String(std::string_view key) const;
  bool Bool(std::string_view key) const;
  std::uint64_t Count(std::string_view key) const;  // a non-negative integer
  double Number(std::string_view key) const;  // finite
  double Positive(std::string_view key) const;
  double NonNegative(std::string_view key) const;
  // lower <= value <= upper, or lower <= value < upper when `upper_open`.
  double InRange(std::string_view key, double lower, double upper, bool upper_open = false) const;
  // lower <= value <= upper, the message ending with `why` (the rule the range comes from).
  double Within(std::string_view key, double lower, double upper, std::string_view why) const;
  // At most `max_size` numbers; `what` names the list in the message.
  std::vector<double> Numbers(std::string_view key, std::size_t max_size, std::string_view why) const;
  // Non-empty array of finite numbers (polynomial coefficients).
  std::vector<double> Numbers(std::string_view key) const;
  // Member `key` verbatim; null when absent.
  nlohmann::json Verbatim(std::string_view key) const;
  // `schema` must equal `expected`.
  void ExpectSchema(std::string_view expected) const;
  // The element of array member `key` at `index`, as an object.
  JsonObject Element(std::string_view key, std::size_t index) const;

  std::string Path(std::string_view key) const { return pointer_ + "/" + std::string(key); }
  [[noreturn]] void Fail(std::string_view key, const std::string& what) const;
  [[noreturn]] void FailHere(const std::string& what) const;
  const nlohmann::json& value() const { return *j_; }

 private:
  const nlohmann::json& Member(std::string_view key, std::string_view expected) const;

  const nlohmann::json* j_;
  const std::string* file_;
  std::string pointer_;
};

// Shortest text that reads back to the same double (for messages).
std::string NumberText(double value);

// "FILE: /pointer: what" (the pointer left out when it is the root).
[[noreturn]] void ThrowJsonError(const std::string& file,
                                 const std::string& pointer,
                                 const std::string& what);

}  // namespace pneumo::model::detail
