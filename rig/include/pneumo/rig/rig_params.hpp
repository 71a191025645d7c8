// Parameters of the virtual bench (`pneumo.rig/1` JSON): deliberately richer than the model of
// eq. 1-4 so that identification and validation meet a real mismatch. Defaults: physics.md §10
// (ISO 6358 substitute valve of §3), mass 27 kg.
//
// File form: { "schema": "pneumo.rig/1", "geometry": {...}, "gas": {...}, "valve_P": {...},
// "valve_N": {...}, "friction": {...}, "sensors": {...}, "mass_kg": 27, ... } with the member
// names below as keys. Every field is optional (default below); an unknown key is an error, so a
// typo never silently falls back to a default.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "pneumo/model/params.hpp"
#include "pneumo/model/sensors.hpp"

namespace pneumo::rig {

inline constexpr const char* kRigSchema = "pneumo.rig/1";

// One ISO 6358 three-way servodistributor (physics.md §3): sonic conductance proportional to the
// spool opening |x| / u_max, critical pressure ratio b, a linear laminar zone for pressure ratios
// above `laminar_ratio` (so the flow is continuous and vanishes at ratio 1), leakage conductance
// at null on both the supply and the exhaust edge, first-order spool lag.
struct ValveParams {
  double sonic_conductance_max_m3_per_s_Pa{1.0e-8};  // C at |x| = u_max, without leakage
  double critical_ratio{0.3};                        // b
  double laminar_ratio{0.995};                       // in (b, 1)
  double leakage_fraction{0.015};                    // C_leak / C_max, on each edge
  double spool_time_constant_s{0.002};               // tau: dx/dt = (w - x) / tau
  double u_max_V{10.0};                              // input (and spool) saturation
  double reference_density_kg_m3{1.185};             // rho_0 of ISO 6358
  double reference_temperature_K{293.15};            // T_0 of ISO 6358
  // A constant mass flow added into the chamber at every opening: how validation plays a box's
  // absolute leakage bound (phi_abs_kg_per_s) on the rig. Not part of pneumo.rig/1 files.
  double flow_offset_kg_per_s{0.0};
};

// Sliding: F = (Fc + (Fs - Fc) exp(-(v / vs)^2)) sgn v + b v. Stuck while |drive| <= Fs.
struct FrictionParams {
  double coulomb_N{20.0};
  double static_N{30.0};
  double stribeck_velocity_m_s{0.02};
  double viscous_N_s_per_m{50.0};
};

struct RigParams {
  model::Geometry geometry;  // 32/20 mm bore/rod, 0.5 m stroke, dead volumes 1e-5 m^3
  model::Gas gas;            // k = 1.2, r = 287 J/(kg K), T = 293.15 K
  ValveParams valve_P;
  // The N valve is a slightly different specimen: 4 % less conductance, b = 0.32.
  ValveParams valve_N{.sonic_conductance_max_m3_per_s_Pa = 0.96e-8, .critical_ratio = 0.32};
  FrictionParams friction;
  double mass_kg{27.0};
  double atmospheric_pressure_Pa{1.0e5};  // F_ext = p_atm (S_P - S_N) = 31.4 N
  double supply_pressure_Pa{7.0e5};
  double exhaust_pressure_Pa{1.0e5};
  double end_stop_margin_m{0.0};  // end stops at +-(stroke/2 - margin)
  model::SensorOptions sensors;   // `ideal` is not part of the file (VirtualRigOptions)
  double sample_time_s{0.004};

  // F_ext = p_atm (S_P - S_N), acting in -y.
  double external_force_N() const {
    return atmospheric_pressure_Pa * (geometry.area_P_m2 - geometry.area_N_m2);
  }
  double upper_stop_m() const { return 0.5 * geometry.stroke_m - end_stop_margin_m; }
};

RigParams DefaultRigParams();

// `name` is the file name used in messages. Throws model::FormatError "NAME: /json/path: what"
// for a missing or wrong schema, an unknown key, a non-number, or a value out of its range.
RigParams RigParamsFromJson(const nlohmann::json& j, const std::string& name);
// Every field, with "schema" (what RigParamsFromJson reads back unchanged).
nlohmann::json ToJson(const RigParams& params);
RigParams ReadRigParams(const std::string& path);

}  // namespace pneumo::rig
