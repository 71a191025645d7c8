#include <algorithm>
#include <cmath>
#include <string>

#include "json_fields.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/limits.hpp"

namespace pneumo::model {
namespace {

using detail::JsonObject;

constexpr double kMinPolytropic = 1.0;   // isothermal
constexpr double kMaxPolytropic = 1.67;  // adiabatic, monatomic gas

constexpr const char* kDegreeWhy =
    "a polynomial of degree 10 at most: the paper's are of degree 5, and above 10 the powers of "
    "p / 1 bar make the sum cancellation";

std::vector<double> Polynomial(const JsonObject& o, std::string_view key) {
  return o.Numbers(key, limits::kMaxFlowCoefficients, kDegreeWhy);
}

// Checks one flow polynomial over [exhaust, supply] on a grid: finite and within `limit`
// everywhere, and for psi positive (formats.md) within a fit's error at the edges.
void CheckFlowPolynomial(const JsonObject& o, std::string_view key, const std::vector<double>& c,
                         double exhaust_Pa, double supply_Pa, double limit, const char* unit,
                         bool is_psi) {
  double peak = 0.0, lowest = INFINITY, lowest_p = exhaust_Pa;
  for (int i = 0; i < limits::kFlowCheckPoints; ++i) {
    const double p_Pa =
        exhaust_Pa + (supply_Pa - exhaust_Pa) * i / (limits::kFlowCheckPoints - 1.0);
    const double x = p_Pa / kPascalPerBar;
    double q = 0.0;
    for (std::size_t k = c.size(); k-- > 0;) q = q * x + c[k];
    const std::string at = " at " + detail::NumberText(x) + " bar";
    if (!std::isfinite(q)) o.Fail(key, "the polynomial overflows" + at);
    if (std::abs(q) > limit) {
      o.Fail(key, "the polynomial reaches " + detail::NumberText(q) + " " + unit + at +
                      ", beyond +-" + detail::NumberText(limit) + " " + unit +
                      " (120 times the paper rig's valve: a wrong unit or fit)");
    }
    peak = std::max(peak, q);
    if (q < lowest) lowest = q, lowest_p = x;
  }
  if (!is_psi) return;
  if (!(peak > 0.0)) {
    o.Fail(key, "psi must be positive (formats.md) on [exhaust, supply]: it is " +
                    detail::NumberText(lowest) + " " + unit + " at " + detail::NumberText(lowest_p) +
                    " bar and nowhere above 0");
  }
  if (lowest < -limits::kPsiNegativeFraction * peak) {
    o.Fail(key, "psi must be positive (formats.md) on [exhaust, supply]: it is " +
                    detail::NumberText(lowest) + " " + unit + " at " + detail::NumberText(lowest_p) +
                    " bar, its peak " + detail::NumberText(peak) +
                    " (a fit may dip below zero by 5 % of its peak at most)");
  }
}

ChamberFlow ChamberFlowFromJson(const JsonObject& o, double exhaust_Pa, double supply_Pa) {
  ChamberFlow f{Polynomial(o, "phi_kg_per_s"), Polynomial(o, "psi_pos_kg_per_s_V"),
                Polynomial(o, "psi_neg_kg_per_s_V")};
  CheckFlowPolynomial(o, "phi_kg_per_s", f.phi_kg_per_s, exhaust_Pa, supply_Pa,
                      limits::kMaxFlowKgPerS, "kg/s", false);
  CheckFlowPolynomial(o, "psi_pos_kg_per_s_V", f.psi_pos_kg_per_s_V, exhaust_Pa, supply_Pa,
                      limits::kMaxFlowGainKgPerSV, "kg/s/V", true);
  CheckFlowPolynomial(o, "psi_neg_kg_per_s_V", f.psi_neg_kg_per_s_V, exhaust_Pa, supply_Pa,
                      limits::kMaxFlowGainKgPerSV, "kg/s/V", true);
  return f;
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

  using namespace limits;
  // The pressures first: the flow polynomials are checked over [exhaust, supply].
  m.exhaust_pressure_Pa = root.Positive("exhaust_pressure_Pa");
  m.supply_pressure_Pa = root.Positive("supply_pressure_Pa");
  (void)root.Within("exhaust_pressure_Pa", 0.0, kMaxPressurePa, kPressureWhy);
  (void)root.Within("supply_pressure_Pa", 0.0, kMaxPressurePa, kPressureWhy);
  if (!(m.supply_pressure_Pa > m.exhaust_pressure_Pa)) {
    root.Fail("supply_pressure_Pa",
              "must be > exhaust_pressure_Pa (" + nlohmann::json(m.exhaust_pressure_Pa).dump() +
                  "), found " + nlohmann::json(m.supply_pressure_Pa).dump());
  }

  const JsonObject geometry = root.Object("geometry");
  constexpr const char* kGeometryWhy = "a cylinder up to 1 m^2 of piston and 10 m of stroke";
  m.geometry.area_P_m2 = geometry.Positive("area_P_m2");
  m.geometry.area_N_m2 = geometry.Positive("area_N_m2");
  (void)geometry.Within("area_P_m2", 0.0, kMaxAreaM2, kGeometryWhy);
  (void)geometry.Within("area_N_m2", 0.0, kMaxAreaM2, kGeometryWhy);
  m.geometry.dead_volume_P_m3 = geometry.NonNegative("dead_volume_P_m3");
  m.geometry.dead_volume_N_m3 = geometry.NonNegative("dead_volume_N_m3");
  (void)geometry.Within("dead_volume_P_m3", 0.0, kMaxVolumeM3, "at most 1 m^3");
  (void)geometry.Within("dead_volume_N_m3", 0.0, kMaxVolumeM3, "at most 1 m^3");
  m.geometry.stroke_m = geometry.Positive("stroke_m");
  (void)geometry.Within("stroke_m", 0.0, kMaxStrokeM, kGeometryWhy);

  const JsonObject gas = root.Object("gas");
  m.gas.polytropic_k = gas.InRange("polytropic_k", kMinPolytropic, kMaxPolytropic);
  m.gas.r_J_per_kg_K = gas.Within("r_J_per_kg_K", kMinGasConstant, kMaxGasConstant, "air 287, hydrogen 4124 J/(kg K)");
  m.gas.temperature_K = gas.Positive("temperature_K");
  (void)gas.Within("temperature_K", 0.0, kMaxTemperatureK, "a working machine's air");

  const JsonObject flow = root.Object("flow");
  const std::string variable = flow.String("pressure_variable");
  if (variable != "bar") {
    flow.Fail("pressure_variable", "expected \"bar\", found \"" + variable + "\"");
  }
  m.flow.P = ChamberFlowFromJson(flow.Object("P"), m.exhaust_pressure_Pa, m.supply_pressure_Pa);
  m.flow.N = ChamberFlowFromJson(flow.Object("N"), m.exhaust_pressure_Pa, m.supply_pressure_Pa);

  const JsonObject mechanics = root.Object("mechanics");
  m.mechanics.mass_kg = mechanics.Positive("mass_kg");
  (void)mechanics.Within("mass_kg", 0.0, kMaxMassKg, "at most 10 t moving");
  m.mechanics.viscous_N_s_per_m =
      mechanics.Within("viscous_N_s_per_m", 0.0, kMaxViscousNsPerM, "at most 1e6 N s/m");
  m.mechanics.dry_friction_N =
      mechanics.Within("dry_friction_N", 0.0, kMaxForceN, "forces up to 1 MN");
  m.mechanics.external_force_N =
      mechanics.Within("external_force_N", -kMaxForceN, kMaxForceN, "forces up to 1 MN");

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
