#include "pneumo/rig/rig_params.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <utility>

#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/limits.hpp"

namespace pneumo::rig {
namespace {

using nlohmann::json;

// A range check with the words that explain it in an error message.
struct Range {
  std::function<bool(double)> ok;
  const char* expected;
};
const Range kOpenUnit{[](double x) { return x > 0.0 && x < 1.0; }, "a number in (0, 1)"};
const Range kFraction{[](double x) { return x >= 0.0 && x < 1.0; }, "a number in [0, 1)"};
// What a rig can mean (model/limits.hpp says why each bound is far outside any real one).
namespace L = model::limits;
const Range kArea{[](double x) { return x > 0.0 && x <= L::kMaxAreaM2; }, "a number in (0, 1] (m^2)"};
const Range kVolume{[](double x) { return x > 0.0 && x <= L::kMaxVolumeM3; }, "a number in (0, 1] (m^3)"};
const Range kStroke{[](double x) { return x > 0.0 && x <= L::kMaxStrokeM; }, "a number in (0, 10] (m)"};
const Range kPolytropic{[](double x) { return x >= 1.0 && x <= 1.67; },
                        "a number in [1, 1.67] (isothermal to adiabatic monatomic)"};
const Range kGasConstant{[](double x) { return x >= L::kMinGasConstant && x <= L::kMaxGasConstant; },
                         "a number in [100, 10000] (air 287, hydrogen 4124 J/(kg K))"};
const Range kTemperature{[](double x) { return x > 0.0 && x <= L::kMaxTemperatureK; },
                         "a number in (0, 1000] (K)"};
const Range kConductance{[](double x) { return x > 0.0 && x <= 1e-5; },
                         "a number in (0, 1e-5] (1000 times the paper's valve)"};
const Range kSpoolTime{[](double x) { return x > 0.0 && x <= 1.0; }, "a number in (0, 1] (s)"};
const Range kVoltage{[](double x) { return x > 0.0 && x <= L::kMaxVoltageV; }, "a number in (0, 1000] (V)"};
const Range kDensity{[](double x) { return x > 0.0 && x <= 100.0; }, "a number in (0, 100] (kg/m^3)"};
const Range kForce{[](double x) { return x >= 0.0 && x <= L::kMaxForceN; }, "a number in [0, 1e6] (N)"};
const Range kVelocity{[](double x) { return x > 0.0 && x <= L::kMaxVelocityMS; }, "a number in (0, 100] (m/s)"};
const Range kViscous{[](double x) { return x >= 0.0 && x <= L::kMaxViscousNsPerM; },
                     "a number in [0, 1e6] (N s/m)"};
const Range kPositionNoise{[](double x) { return x >= 0.0 && x <= L::kMaxStrokeM; }, "a number in [0, 10] (m)"};
const Range kPressureNoise{[](double x) { return x >= 0.0 && x <= L::kMaxPressurePa; },
                           "a number in [0, 1e7] (Pa)"};
const Range kPressure{[](double x) { return x > 0.0 && x <= L::kMaxPressurePa; },
                      "a number in (0, 1e7] (Pa, up to 100 bar)"};
const Range kVelocityNoise{[](double x) { return x >= 0.0 && x <= L::kMaxVelocityMS; }, "a number in [0, 100] (m/s)"};
const Range kCutoff{[](double x) { return x > 0.0 && x <= 1e5; }, "a number in (0, 1e5] (Hz)"};
const Range kMass{[](double x) { return x > 0.0 && x <= L::kMaxMassKg; }, "a number in (0, 10000] (kg)"};
const Range kMargin{[](double x) { return x >= 0.0 && x <= L::kMaxStrokeM; }, "a number in [0, 10] (m)"};
const Range kSampleTime{[](double x) { return x >= L::kMinSampleTimeS && x <= L::kMaxSampleTimeS; },
                        "a number in [0.0001, 1] (s)"};

// Reads the optional members of one JSON object, remembering which keys it knows, so that
// Finish() can reject the rest by name.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string name, std::string pointer)
      : j_(j), name_(std::move(name)), pointer_(std::move(pointer)) {
    if (!j_.is_object()) Fail(pointer_.empty() ? "/" : pointer_, "expected a JSON object");
  }

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw model::FormatError(name_ + ": " + path + ": " + what);
  }
  std::string PathOf(const std::string& key) const { return pointer_ + "/" + key; }

  void Number(const std::string& key, double* out, const Range& range) {
    known_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) return;
    if (!it->is_number()) Fail(PathOf(key), std::string("expected ") + range.expected);
    const double value = it->get<double>();
    if (!std::isfinite(value) || !range.ok(value)) {
      Fail(PathOf(key), std::string("expected ") + range.expected + ", got " + it->dump());
    }
    *out = value;
  }

  void Integer(const std::string& key, int* out, int lo, int hi) {
    known_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) return;
    const std::string expected =
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!it->is_number_integer()) Fail(PathOf(key), "expected " + expected);
    const auto value = it->get<long long>();
    if (value < lo || value > hi) Fail(PathOf(key), "expected " + expected + ", got " + it->dump());
    *out = static_cast<int>(value);
  }

  // The sub-object under `key`, or nullptr when absent.
  const json* Object(const std::string& key) {
    known_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  void Known(const std::string& key) { known_.insert(key); }

  void Finish() const {
    for (const auto& item : j_.items()) {
      if (known_.count(item.key()) == 0) {
        std::string expected;
        for (const auto& k : known_) expected += (expected.empty() ? "" : ", ") + k;
        Fail(PathOf(item.key()), "unknown key (expected one of: " + expected + ")");
      }
    }
  }

  const std::string& name() const { return name_; }

 private:
  const json& j_;
  std::string name_;
  std::string pointer_;
  std::set<std::string> known_;
};

template <class Fill>
void ReadObject(ObjectReader* parent, const std::string& key, Fill fill) {
  if (const json* sub = parent->Object(key)) {
    ObjectReader reader(*sub, parent->name(), parent->PathOf(key));
    fill(&reader);
    reader.Finish();
  }
}

void ReadValve(ObjectReader* r, ValveParams* v) {
  r->Number("sonic_conductance_max_m3_per_s_Pa", &v->sonic_conductance_max_m3_per_s_Pa, kConductance);
  r->Number("critical_ratio", &v->critical_ratio, kOpenUnit);
  r->Number("laminar_ratio", &v->laminar_ratio, kOpenUnit);
  r->Number("leakage_fraction", &v->leakage_fraction, kFraction);
  r->Number("spool_time_constant_s", &v->spool_time_constant_s, kSpoolTime);
  r->Number("u_max_V", &v->u_max_V, kVoltage);
  r->Number("reference_density_kg_m3", &v->reference_density_kg_m3, kDensity);
  r->Number("reference_temperature_K", &v->reference_temperature_K, kTemperature);
  if (v->laminar_ratio <= v->critical_ratio) {
    r->Fail(r->PathOf("laminar_ratio"), "expected a number > critical_ratio");
  }
}

json ValveToJson(const ValveParams& v) {
  return {{"sonic_conductance_max_m3_per_s_Pa", v.sonic_conductance_max_m3_per_s_Pa},
          {"critical_ratio", v.critical_ratio},
          {"laminar_ratio", v.laminar_ratio},
          {"leakage_fraction", v.leakage_fraction},
          {"spool_time_constant_s", v.spool_time_constant_s},
          {"u_max_V", v.u_max_V},
          {"reference_density_kg_m3", v.reference_density_kg_m3},
          {"reference_temperature_K", v.reference_temperature_K}};
}

}  // namespace

RigParams DefaultRigParams() { return RigParams{}; }

RigParams RigParamsFromJson(const json& j, const std::string& name) {
  RigParams p = DefaultRigParams();
  ObjectReader top(j, name, "");
  top.Known("schema");
  const auto schema = j.find("schema");
  if (schema == j.end())
    top.Fail("/schema", std::string("missing; expected \"") + kRigSchema + "\"");
  if (!schema->is_string() || schema->get<std::string>() != kRigSchema) {
    top.Fail("/schema", std::string("expected \"") + kRigSchema + "\", got " + schema->dump());
  }

  ReadObject(&top, "geometry", [&](ObjectReader* r) {
    r->Number("area_P_m2", &p.geometry.area_P_m2, kArea);
    r->Number("area_N_m2", &p.geometry.area_N_m2, kArea);
    r->Number("dead_volume_P_m3", &p.geometry.dead_volume_P_m3, kVolume);
    r->Number("dead_volume_N_m3", &p.geometry.dead_volume_N_m3, kVolume);
    r->Number("stroke_m", &p.geometry.stroke_m, kStroke);
  });
  ReadObject(&top, "gas", [&](ObjectReader* r) {
    r->Number("polytropic_k", &p.gas.polytropic_k, kPolytropic);
    r->Number("r_J_per_kg_K", &p.gas.r_J_per_kg_K, kGasConstant);
    r->Number("temperature_K", &p.gas.temperature_K, kTemperature);
  });
  ReadObject(&top, "valve_P", [&](ObjectReader* r) { ReadValve(r, &p.valve_P); });
  ReadObject(&top, "valve_N", [&](ObjectReader* r) { ReadValve(r, &p.valve_N); });
  ReadObject(&top, "friction", [&](ObjectReader* r) {
    r->Number("coulomb_N", &p.friction.coulomb_N, kForce);
    r->Number("static_N", &p.friction.static_N, kForce);
    r->Number("stribeck_velocity_m_s", &p.friction.stribeck_velocity_m_s, kVelocity);
    r->Number("viscous_N_s_per_m", &p.friction.viscous_N_s_per_m, kViscous);
    if (p.friction.static_N < p.friction.coulomb_N) {
      r->Fail(r->PathOf("static_N"), "expected a number >= coulomb_N");
    }
  });
  ReadObject(&top, "sensors", [&](ObjectReader* r) {
    r->Number("position_noise_m", &p.sensors.position_noise_m, kPositionNoise);
    r->Number("pressure_noise_Pa", &p.sensors.pressure_noise_Pa, kPressureNoise);
    r->Integer("adc_bits", &p.sensors.adc_bits, 1, 32);
    r->Number("position_span_m", &p.sensors.position_span_m, kStroke);
    r->Number("pressure_span_Pa", &p.sensors.pressure_span_Pa, kPressure);
    r->Number("velocity_cutoff_Hz", &p.sensors.velocity_cutoff_Hz, kCutoff);
    r->Number("velocity_noise_m_s", &p.sensors.velocity_noise_m_s, kVelocityNoise);
    r->Number("velocity_span_m_s", &p.sensors.velocity_span_m_s, kVelocity);
  });
  top.Number("mass_kg", &p.mass_kg, kMass);
  top.Number("atmospheric_pressure_Pa", &p.atmospheric_pressure_Pa, kPressure);
  top.Number("supply_pressure_Pa", &p.supply_pressure_Pa, kPressure);
  top.Number("exhaust_pressure_Pa", &p.exhaust_pressure_Pa, kPressure);
  top.Number("end_stop_margin_m", &p.end_stop_margin_m, kMargin);
  top.Number("sample_time_s", &p.sample_time_s, kSampleTime);
  top.Finish();

  if (p.supply_pressure_Pa <= p.exhaust_pressure_Pa) {
    top.Fail("/supply_pressure_Pa", "expected a number > exhaust_pressure_Pa");
  }
  if (p.end_stop_margin_m >= 0.5 * p.geometry.stroke_m) {
    top.Fail("/end_stop_margin_m", "expected a number < stroke_m / 2");
  }
  return p;
}

json ToJson(const RigParams& p) {
  json j;
  j["schema"] = kRigSchema;
  j["geometry"] = {{"area_P_m2", p.geometry.area_P_m2},
                   {"area_N_m2", p.geometry.area_N_m2},
                   {"dead_volume_P_m3", p.geometry.dead_volume_P_m3},
                   {"dead_volume_N_m3", p.geometry.dead_volume_N_m3},
                   {"stroke_m", p.geometry.stroke_m}};
  j["gas"] = {{"polytropic_k", p.gas.polytropic_k},
              {"r_J_per_kg_K", p.gas.r_J_per_kg_K},
              {"temperature_K", p.gas.temperature_K}};
  j["valve_P"] = ValveToJson(p.valve_P);
  j["valve_N"] = ValveToJson(p.valve_N);
  j["friction"] = {{"coulomb_N", p.friction.coulomb_N},
                   {"static_N", p.friction.static_N},
                   {"stribeck_velocity_m_s", p.friction.stribeck_velocity_m_s},
                   {"viscous_N_s_per_m", p.friction.viscous_N_s_per_m}};
  j["sensors"] = {{"position_noise_m", p.sensors.position_noise_m},
                  {"pressure_noise_Pa", p.sensors.pressure_noise_Pa},
                  {"adc_bits", p.sensors.adc_bits},
                  {"position_span_m", p.sensors.position_span_m},
                  {"pressure_span_Pa", p.sensors.pressure_span_Pa},
                  {"velocity_cutoff_Hz", p.sensors.velocity_cutoff_Hz},
                  {"velocity_noise_m_s", p.sensors.velocity_noise_m_s},
                  {"velocity_span_m_s", p.sensors.velocity_span_m_s}};
  j["mass_kg"] = p.mass_kg;
  j["atmospheric_pressure_Pa"] = p.atmospheric_pressure_Pa;
  j["supply_pressure_Pa"] = p.supply_pressure_Pa;
  j["exhaust_pressure_Pa"] = p.exhaust_pressure_Pa;
  j["end_stop_margin_m"] = p.end_stop_margin_m;
  j["sample_time_s"] = p.sample_time_s;
  return j;
}

RigParams ReadRigParams(const std::string& path) {
  return RigParamsFromJson(model::ReadJsonFile(path), path);
}

}  // namespace pneumo::rig
