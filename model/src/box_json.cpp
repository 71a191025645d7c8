#include "json_fields.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/limits.hpp"

namespace pneumo::model {

UncertaintyBox BoxFromJson(const nlohmann::json& j,
                           const std::string& name,
                           const std::string& pointer) {
  const detail::JsonObject root(j, name, pointer);
  root.ExpectSchema("pneumo.box/1");
  constexpr bool kOpen = true;
  UncertaintyBox box;
  box.viscous_rel = root.InRange("viscous_rel", 0.0, 1.0, kOpen);
  // Dry friction may vanish entirely (factor 0); the other parameters may not.
  box.dry_friction_rel = root.InRange("dry_friction_rel", 0.0, 1.0);
  box.phi_rel = root.InRange("phi_rel", 0.0, 1.0, kOpen);
  box.psi_rel = root.InRange("psi_rel", 0.0, 1.0, kOpen);
  box.mass_rel = root.InRange("mass_rel", 0.0, 1.0, kOpen);
  box.dry_friction_rate_N_per_s = root.NonNegative("dry_friction_rate_N_per_s");
  // Friction levels are at most limits::kMaxForceN; reaching it within a millisecond is the
  // fastest change that means anything at a sample time of 0.1 ms or more.
  (void)root.Within("dry_friction_rate_N_per_s", 0.0, 1e3 * limits::kMaxForceN, "at most 1 MN per ms");
  // Optional (formats.md, default 0): an absolute bound on the leakage flow, per chamber.
  if (root.Has("phi_abs_kg_per_s")) {
    box.phi_abs_kg_per_s = root.Within("phi_abs_kg_per_s", 0.0, limits::kMaxFlowKgPerS,
                                       "at most 1 kg/s, 120 times the paper valve's full flow");
  }
  return box;
}

nlohmann::json ToJson(const UncertaintyBox& box) {
  nlohmann::json j = {{"schema", "pneumo.box/1"},
          {"viscous_rel", box.viscous_rel},
          {"dry_friction_rel", box.dry_friction_rel},
          {"phi_rel", box.phi_rel},
          {"psi_rel", box.psi_rel},
          {"mass_rel", box.mass_rel},
          {"dry_friction_rate_N_per_s", box.dry_friction_rate_N_per_s}};
  // Written only when it bounds something: a box without it stays readable by the readers that
  // predate the key (formats.md: they refuse it non-zero).
  if (box.phi_abs_kg_per_s != 0.0) j["phi_abs_kg_per_s"] = box.phi_abs_kg_per_s;
  return j;
}

}  // namespace pneumo::model
