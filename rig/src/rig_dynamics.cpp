#include "pneumo/rig/rig_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "pneumo/rig/iso_valve.hpp"

namespace pneumo::rig {
namespace {

double VolumeP(const RigParams& p, double y_m) {
  return p.geometry.dead_volume_P_m3 + p.geometry.area_P_m2 * (0.5 * p.geometry.stroke_m + y_m);
}
double VolumeN(const RigParams& p, double y_m) {
  return p.geometry.dead_volume_N_m3 + p.geometry.area_N_m2 * (0.5 * p.geometry.stroke_m - y_m);
}

}  // namespace

double SlidingFriction(const FrictionParams& f, double v_m_s, double direction) {
  const double z = v_m_s / f.stribeck_velocity_m_s;
  return (f.coulomb_N + (f.static_N - f.coulomb_N) * std::exp(-z * z)) * direction +
         f.viscous_N_s_per_m * v_m_s;
}

double RigSystem::DriveForce(const State& x) const {
  const auto& g = params->geometry;
  return g.area_P_m2 * x.p_P_Pa - g.area_N_m2 * x.p_N_Pa - params->external_force_N();
}

RigSystem::State RigSystem::Rate(const State& x, model::Motion motion) const {
  const RigParams& p = *params;
  const double rT = p.gas.r_J_per_kg_K * p.gas.temperature_K;
  const double krT = p.gas.polytropic_k * rT;
  const double v = motion == model::Motion::kStuck ? 0.0 : x.v_m_s;

  const double q_P = ChamberMassFlow(p, Chamber::kP, x.spool_P_V, x.p_P_Pa);
  const double q_N = ChamberMassFlow(p, Chamber::kN, x.spool_N_V, x.p_N_Pa);

  State d;
  d.p_P_Pa = krT / VolumeP(p, x.y_m) * (q_P - p.geometry.area_P_m2 * x.p_P_Pa * v / rT);
  d.p_N_Pa = krT / VolumeN(p, x.y_m) * (q_N + p.geometry.area_N_m2 * x.p_N_Pa * v / rT);
  if (motion != model::Motion::kStuck) {
    // The direction of sliding is the mode's, fixed over a step (so at v = 0 just after
    // breakaway the friction is F_s against the drive that exceeded it).
    const double friction = SlidingFriction(p.friction, v, model::Direction(motion));
    d.v_m_s = (DriveForce(x) - friction) / p.mass_kg;
    d.y_m = v;
  }
  const double w_P = std::clamp(u_V, -p.valve_P.u_max_V, p.valve_P.u_max_V);
  const double w_N = std::clamp(-u_V, -p.valve_N.u_max_V, p.valve_N.u_max_V);
  d.spool_P_V = (w_P - x.spool_P_V) / p.valve_P.spool_time_constant_s;
  d.spool_N_V = (w_N - x.spool_N_V) / p.valve_N.spool_time_constant_s;
  return d;
}

RigState RigRestState(const RigParams& params, double y_m) {
  const double s_P = params.geometry.area_P_m2;
  const double s_N = params.geometry.area_N_m2;
  const double mean = 0.5 * (params.exhaust_pressure_Pa + params.supply_pressure_Pa);
  // S_P (2 mean - p_N) - S_N p_N = F_ext.
  RigState x;
  x.p_N_Pa = (2.0 * s_P * mean - params.external_force_N()) / (s_P + s_N);
  x.p_P_Pa = 2.0 * mean - x.p_N_Pa;
  x.y_m = y_m;
  return x;
}

}  // namespace pneumo::rig
