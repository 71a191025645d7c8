#include "pneumo/model/canonical_json.hpp"

#include <cstdio>

namespace pneumo::model {
namespace {

void Append(const nlohmann::json& v, std::string* out) {
  switch (v.type()) {
    case nlohmann::json::value_t::object: {
      // nlohmann::json keeps objects in a std::map: iteration is already in byte order.
      out->push_back('{');
      bool first = true;
      for (const auto& [key, member] : v.items()) {
        if (!first) out->push_back(',');
        first = false;
        *out += nlohmann::json(key).dump();
        out->push_back(':');
        Append(member, out);
      }
      out->push_back('}');
      return;
    }
    case nlohmann::json::value_t::array: {
      out->push_back('[');
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i > 0) out->push_back(',');
        Append(v[i], out);
      }
      out->push_back(']');
      return;
    }
    case nlohmann::json::value_t::number_float: {
      char text[40];
      std::snprintf(text, sizeof text, "%.17g", v.get<double>());
      *out += text;
      return;
    }
    default:  // strings, integers, booleans, null: nlohmann's compact form is the canonical one
      *out += v.dump();
      return;
  }
}

}  // namespace

std::string CanonicalJson(const nlohmann::json& value) {
  std::string out;
  Append(value, &out);
  return out;
}

}  // namespace pneumo::model
