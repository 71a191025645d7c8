#include "pneumo/tune/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace pneumo::tune {

MassRange ParseMassRange(const std::string& text) {
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument("--mass-range '" + text + "': " + why +
                                 " (expected LO:HI in kg, e.g. 15:50)");
  };
  // The whole text must be "number:number"; strtod stops at the first character it cannot use.
  const auto number = [&](const std::string& part, const char* which) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size()) throw fail(std::string(which) + " is not a number");
    return x;
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw fail("no ':'");
  const MassRange r{number(text.substr(0, colon), "LO"), number(text.substr(colon + 1), "HI")};
  // 10 t at most, as a model's mass (model/limits.hpp).
  if (!std::isfinite(r.lo_kg) || !std::isfinite(r.hi_kg) || !(r.lo_kg > 0.0) || !(r.hi_kg >= r.lo_kg) ||
      r.hi_kg > 1e4)
    throw fail("needs 0 < LO <= HI <= 10000");
  return r;
}

MassRange BoxMassRange(const model::Model& nominal, const model::UncertaintyBox& box) {
  const double m = nominal.mechanics.mass_kg;
  return {m * (1.0 - box.mass_rel), m * (1.0 + box.mass_rel)};
}

void WidenMass(const MassRange& range, model::Model* nominal, model::UncertaintyBox* box) {
  const MassRange own = BoxMassRange(*nominal, *box);
  const double lo = std::min(own.lo_kg, range.lo_kg), hi = std::max(own.hi_kg, range.hi_kg);
  nominal->mechanics.mass_kg = 0.5 * (lo + hi);
  box->mass_rel = (hi - lo) / (hi + lo);
}

nlohmann::json ToJson(const MassRange& range) { return {range.lo_kg, range.hi_kg}; }

}  // namespace pneumo::tune
