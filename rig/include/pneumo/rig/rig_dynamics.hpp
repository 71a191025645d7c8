// The rig's continuous dynamics, as the hybrid System that model::IntegrateStickSlip advances.
//
//   dp_P/dt = k r T / V_P(y) [ q_P(x_P, p_P) - S_P p_P v / (r T) ]      (eq. 1 with ISO flows)
//   dp_N/dt = k r T / V_N(y) [ q_N(x_N, p_N) + S_N p_N v / (r T) ]
//   M dv/dt = S_P p_P - S_N p_N - F_ext - F_f(v),   dy/dt = v
//   dx_P/dt = (sat(u) - x_P) / tau_P,   dx_N/dt = (sat(-u) - x_N) / tau_N   (spool lag)
//
// F_f(v) = (Fc + (Fs - Fc) exp(-(v/vs)^2)) sgn v + b v while sliding (sgn v is the
// direction of the sliding mode); while stuck v = 0 and
// the carriage stays until |S_P p_P - S_N p_N - F_ext| > Fs. End stops at +-upper_stop_m().
#pragma once

#include "pneumo/model/actuator.hpp"
#include "pneumo/model/stick_slip.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig {

struct RigState {
  double p_P_Pa{};
  double p_N_Pa{};
  double v_m_s{};
  double y_m{};
  double spool_P_V{};  // spool of the P valve, in input volts
  double spool_N_V{};  // spool of the N valve (its own input is -u)

  model::State actuator() const { return {p_P_Pa, p_N_Pa, v_m_s, y_m}; }
};

inline RigState operator+(const RigState& a, const RigState& b) {
  return {a.p_P_Pa + b.p_P_Pa,
          a.p_N_Pa + b.p_N_Pa,
          a.v_m_s + b.v_m_s,
          a.y_m + b.y_m,
          a.spool_P_V + b.spool_P_V,
          a.spool_N_V + b.spool_N_V};
}
inline RigState operator*(double h, const RigState& a) {
  return {h * a.p_P_Pa, h * a.p_N_Pa, h * a.v_m_s, h * a.y_m, h * a.spool_P_V, h * a.spool_N_V};
}

// Sliding friction (Stribeck + viscous) at velocity v while sliding in `direction` (+1 towards
// +y, -1 towards -y; model::Direction of the mode): positive opposes +y.
double SlidingFriction(const FrictionParams& friction, double v_m_s, double direction);

// The rig with the input held at u_V. `params` must outlive it.
struct RigSystem {
  using State = RigState;

  const RigParams* params{};
  double u_V{};

  State Rate(const State& x, model::Motion motion) const;
  double DriveForce(const State& x) const;
  double BreakawayForce(const State&) const { return params->friction.static_N; }
  double lower_stop_m() const { return -params->upper_stop_m(); }
  double upper_stop_m() const { return params->upper_stop_m(); }
};

// At rest at y: S_P p_P - S_N p_N = F_ext, (p_P + p_N) / 2 halfway between exhaust and supply
// (the rule of model::RestState), spools at 0.
RigState RigRestState(const RigParams& params, double y_m);

}  // namespace pneumo::rig
