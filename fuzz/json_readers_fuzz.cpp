// libFuzzer target: the JSON readers. The input is parsed once (pneumo's parser: depth limit,
// duplicate keys) and handed to every reader: model, box, gains, trajectory and spec. Each checks
// the schema first, so a mutated model file mostly exercises the model reader; all five must
// return a value or throw FormatError whatever the document. An accepted value must survive
// ToJson and a second read.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/validate/spec.hpp"

namespace {

// Reads `j` with `read`; a value it accepts must be accepted again once written with ToJson (a
// FormatError there escapes and aborts).
template <typename Read>
void Try(const nlohmann::json& j, Read read) {
  std::optional<decltype(read(j))> value;
  try {
    value.emplace(read(j));
  } catch (const pneumo::model::FormatError&) {
    return;
  }
  (void)read(pneumo::model::ParseJson(ToJson(*value).dump(), "fuzz-again.json"));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace m = pneumo::model;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string name = "fuzz.json";
  nlohmann::json j;
  try {
    j = m::ParseJson(text, name);
  } catch (const m::FormatError&) {
    return 0;
  }
  Try(j, [&](const nlohmann::json& x) { return m::ModelFromJson(x, name); });
  Try(j, [&](const nlohmann::json& x) { return m::BoxFromJson(x, name); });
  Try(j, [&](const nlohmann::json& x) { return m::GainsFromJson(x, name); });
  Try(j, [&](const nlohmann::json& x) {
    m::Trajectory t = m::TrajectoryFromJson(x, name);
    // Simulations count duration / sample time samples: an accepted trajectory has a finite
    // duration and a finite reference everywhere.
    FUZZ_REQUIRE(std::isfinite(t.duration_s()) && t.duration_s() > 0.0);
    for (const double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const m::ReferencePoint r = t.At(f * t.duration_s());
      FUZZ_REQUIRE(std::isfinite(r.y_m) && std::isfinite(r.dy_m_s) && std::isfinite(r.ddy_m_s2) &&
                   std::isfinite(r.dddy_m_s3));
    }
    return t;
  });
  Try(j, [&](const nlohmann::json& x) { return pneumo::validate::SpecFromJson(x, name); });
  return 0;
}
