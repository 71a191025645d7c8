#include <cmath>

#include "json_fields.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::model {
namespace {

using detail::JsonObject;

constexpr double kMinPolytropic = 1.0;   // isothermal
constexpr double kMaxPolytropic = 1.67;  // adiabatic, monatomic gas

ChamberFlow ChamberFlowFromJson(const JsonObject& o) {
  return {
      o.Numbers("phi_kg_per_s"), o.Numbers("psi_pos_kg_per_s_V"), o.Numbers("psi_neg_kg_per_s_V")};
}

nlohmann::json ToJson(const ChamberFlow& f) {
  return {{"phi_kg_per_s", f.phi_kg_per_s},
          {"psi_pos_kg_per_s_V", f.psi_pos_kg_per_s_V},
          {"psi_neg_kg_per_s_V", f.psi_neg_kg_per_s_V}};
}

}  // namespace

Model ModelFromJson(const nlohmann::json& j, const std::string& name, const std::string& pointer) {
  const JsonObject root(j, name, pointer);
  root.ExpectSchema("pneumo.model/1");
  Model m;

  const JsonObject geometry = root.Object("geometry");
  m.geometry.area_P_m2 = geometry.Positive("area_P_m2");
  m.geometry.area_N_m2 = geometry.Positive("area_N_m2");
  m.geometry.dead_volume_P_m3 = geometry.NonNegative("dead_volume_P_m3");
  m.geometry.dead_volume_N_m3 = geometry.NonNegative("dead_volume_N_m3");
  m.geometry.stroke_m = geometry.Positive("stroke_m");

  const JsonObject gas = root.Object("gas");
  m.gas.polytropic_k = gas.InRange("polytropic_k", kMinPolytropic, kMaxPolytropic);
  m.gas.r_J_per_kg_K = gas.Positive("r_J_per_kg_K");
  m.gas.temperature_K = gas.Positive("temperature_K");

  const JsonObject flow = root.Object("flow");
  const std::string variable = flow.String("pressure_variable");
  if (variable != "bar") {
    flow.Fail("pressure_variable", "expected \"bar\", found \"" + variable + "\"");
  }
  m.flow.P = ChamberFlowFromJson(flow.Object("P"));
  m.flow.N = ChamberFlowFromJson(flow.Object("N"));

  const JsonObject mechanics = root.Object("mechanics");
  m.mechanics.mass_kg = mechanics.Positive("mass_kg");
  m.mechanics.viscous_N_s_per_m = mechanics.NonNegative("viscous_N_s_per_m");
  m.mechanics.dry_friction_N = mechanics.NonNegative("dry_friction_N");
  m.mechanics.external_force_N = mechanics.Number("external_force_N");

  m.exhaust_pressure_Pa = root.Positive("exhaust_pressure_Pa");
  m.supply_pressure_Pa = root.Positive("supply_pressure_Pa");
  if (!(m.supply_pressure_Pa > m.exhaust_pressure_Pa)) {
    root.Fail("supply_pressure_Pa",
              "must be > exhaust_pressure_Pa (" + nlohmann::json(m.exhaust_pressure_Pa).dump() +
                  "), found " + nlohmann::json(m.supply_pressure_Pa).dump());
  }
  m.fit = root.Verbatim("fit");
  m.provenance = root.Verbatim("provenance");
  return m;
}

nlohmann::json ToJson(const Model& m) {
  nlohmann::json j = {
      {"schema", "pneumo.model/1"},
      {"geometry",
       {{"area_P_m2", m.geometry.area_P_m2},
        {"area_N_m2", m.geometry.area_N_m2},
        {"dead_volume_P_m3", m.geometry.dead_volume_P_m3},
        {"dead_volume_N_m3", m.geometry.dead_volume_N_m3},
        {"stroke_m", m.geometry.stroke_m}}},
      {"gas",
       {{"polytropic_k", m.gas.polytropic_k},
        {"r_J_per_kg_K", m.gas.r_J_per_kg_K},
        {"temperature_K", m.gas.temperature_K}}},
      {"flow", {{"pressure_variable", "bar"}, {"P", ToJson(m.flow.P)}, {"N", ToJson(m.flow.N)}}},
      {"mechanics",
       {{"mass_kg", m.mechanics.mass_kg},
        {"viscous_N_s_per_m", m.mechanics.viscous_N_s_per_m},
        {"dry_friction_N", m.mechanics.dry_friction_N},
        {"external_force_N", m.mechanics.external_force_N}}},
      {"supply_pressure_Pa", m.supply_pressure_Pa},
      {"exhaust_pressure_Pa", m.exhaust_pressure_Pa},
  };
  if (!m.fit.is_null()) j["fit"] = m.fit;
  if (!m.provenance.is_null()) j["provenance"] = m.provenance;
  return j;
}

}  // namespace pneumo::model
