#include "json_fields.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "pneumo/model/errors.hpp"

namespace pneumo::model::detail {
namespace {

std::string Found(const nlohmann::json& j) {
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 40) + "...";
  return std::string(j.type_name()) + " " + text;
}

std::string Text(double value) { return NumberText(value); }

}  // namespace

std::string NumberText(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  PNEUMO_CHECK(ec == std::errc());
  return std::string(buffer, end);
}

void ThrowJsonError(const std::string& file, const std::string& pointer, const std::string& what) {
  throw FormatError(file + ": " + (pointer.empty() ? std::string() : pointer + ": ") + what);
}

JsonObject::JsonObject(const nlohmann::json& j, const std::string& file, std::string pointer)
    : j_(&j), file_(&file), pointer_(std::move(pointer)) {
  if (!j.is_object()) {
    ThrowJsonError(file, pointer_, "expected an object, found " + Found(j));
  }
}

void JsonObject::Fail(std::string_view key, const std::string& what) const {
  ThrowJsonError(*file_, Path(key), what);
}

void JsonObject::FailHere(const std::string& what) const { ThrowJsonError(*file_, pointer_, what); }

bool JsonObject::Has(std::string_view key) const { return j_->contains(key); }

const nlohmann::json& JsonObject::Member(std::string_view key, std::string_view expected) const {
  const auto it = j_->find(key);
  if (it == j_->end()) Fail(key, "missing required " + std::string(expected));
  return *it;
}

JsonObject JsonObject::Object(std::string_view key) const {
  return JsonObject(Member(key, "object"), *file_, Path(key));
}

const nlohmann::json& JsonObject::Array(std::string_view key) const {
  const nlohmann::json& a = Member(key, "array");
  if (!a.is_array()) Fail(key, "expected an array, found " + Found(a));
  if (a.empty()) Fail(key, "expected a non-empty array");
  return a;
}

std::string JsonObject::String(std::string_view key) const {
  const nlohmann::json& s = Member(key, "string");
  if (!s.is_string()) Fail(key, "expected a string, found " + Found(s));
  return s.get<std::string>();
}

bool JsonObject::Bool(std::string_view key) const {
  const nlohmann::json& b = Member(key, "true or false");
  if (!b.is_boolean()) Fail(key, "expected true or false, found " + Found(b));
  return b.get<bool>();
}

std::uint64_t JsonObject::Count(std::string_view key) const {
  const nlohmann::json& n = Member(key, "non-negative integer");
  // A parsed file holds 10 as unsigned; JSON built in code may hold it as a signed integer.
  const bool ok = n.is_number_unsigned() || (n.is_number_integer() && n.get<std::int64_t>() >= 0);
  if (!ok) Fail(key, "expected a non-negative integer, found " + Found(n));
  return n.get<std::uint64_t>();
}

double JsonObject::Number(std::string_view key) const {
  const nlohmann::json& n = Member(key, "number");
  if (!n.is_number()) Fail(key, "expected a number, found " + Found(n));
  const double value = n.get<double>();
  if (!std::isfinite(value)) Fail(key, "expected a finite number");
  return value;
}

double JsonObject::Positive(std::string_view key) const {
  const double value = Number(key);
  if (!(value > 0.0)) Fail(key, "must be > 0, found " + Text(value));
  return value;
}

double JsonObject::NonNegative(std::string_view key) const {
  const double value = Number(key);
  if (!(value >= 0.0)) Fail(key, "must be >= 0, found " + Text(value));
  return value;
}

double JsonObject::InRange(std::string_view key,
                           double lower,
                           double upper,
                           bool upper_open) const {
  const double value = Number(key);
  const bool ok = value >= lower && (upper_open ? value < upper : value <= upper);
  if (!ok) {
    Fail(key,
         "must be in [" + Text(lower) + ", " + Text(upper) + (upper_open ? ")" : "]") + ", found " +
             Text(value));
  }
  return value;
}

double JsonObject::Within(std::string_view key, double lower, double upper,
                          std::string_view why) const {
  const double value = Number(key);
  if (!(value >= lower && value <= upper)) {
    Fail(key, "must be in [" + Text(lower) + ", " + Text(upper) + "], found " + Text(value) + " (" +
                  std::string(why) + ")");
  }
  return value;
}

std::vector<double> JsonObject::Numbers(std::string_view key, std::size_t max_size,
                                        std::string_view why) const {
  const nlohmann::json& a = Array(key);
  if (a.size() > max_size) {
    Fail(key, "at most " + std::to_string(max_size) + " numbers, found " + std::to_string(a.size()) +
                  " (" + std::string(why) + ")");
  }
  return Numbers(key);
}

std::vector<double> JsonObject::Numbers(std::string_view key) const {
  const nlohmann::json& a = Array(key);
  std::vector<double> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string path = Path(key) + "/" + std::to_string(i);
    if (!a[i].is_number()) ThrowJsonError(*file_, path, "expected a number, found " + Found(a[i]));
    const double value = a[i].get<double>();
    if (!std::isfinite(value)) ThrowJsonError(*file_, path, "expected a finite number");
    out.push_back(value);
  }
  return out;
}

nlohmann::json JsonObject::Verbatim(std::string_view key) const {
  const auto it = j_->find(key);
  return it == j_->end() ? nlohmann::json() : *it;
}

void JsonObject::ExpectSchema(std::string_view expected) const {
  const std::string found = String("schema");
  if (found != expected) {
    Fail("schema", "expected \"" + std::string(expected) + "\", found \"" + found + "\"");
  }
}

JsonObject JsonObject::Element(std::string_view key, std::size_t index) const {
  const nlohmann::json& a = Array(key);
  PNEUMO_CHECK(index < a.size());
  return JsonObject(a[index], *file_, Path(key) + "/" + std::to_string(index));
}

}  // namespace pneumo::model::detail
