// The actuator of the paper, eq. 1-4, written once for any scalar (double, ceres::Jet).
//
//   dp_P/dt = k r T / V_P(y) [ q_P(u, p_P)  - S_P p_P v / (r T) ]
//   dp_N/dt = k r T / V_N(y) [ q_N(-u, p_N) + S_N p_N v / (r T) ]
//   M dv/dt = S_P p_P - S_N p_N - b v - F_f - F_ext,     dy/dt = v
//
// with V_P(y) = V_P0 + S_P (stroke/2 + y), V_N(y) = V_N0 + S_N (stroke/2 - y), y from mid-stroke,
// and the polynomial flow q(w, p) = phi(p) + psi(p, sgn w) w of eq. 2 in p / 1e5 Pa.
// Dry friction F_f is an input here: its stick-slip logic lives in the integrator.
#pragma once

#include <span>

#include "pneumo/model/params.hpp"

namespace pneumo::model {

template <typename T>
struct FlowPolynomialsT {
  std::span<const T> phi;
  std::span<const T> psi_pos;
  std::span<const T> psi_neg;
};

// Every parameter of eq. 1-4 as scalars of type T; the flow polynomials are views.
template <typename T>
struct ActuatorParams {
  T area_P_m2{}, area_N_m2{}, dead_volume_P_m3{}, dead_volume_N_m3{}, stroke_m{};
  T polytropic_k{}, r_J_per_kg_K{}, temperature_K{};
  FlowPolynomialsT<T> flow_P, flow_N;
  T mass_kg{}, viscous_N_s_per_m{}, external_force_N{};
};

// A view on a Model (which must outlive it).
ActuatorParams<double> ParamsOf(const Model& model);
ActuatorParams<double> ParamsOf(const Model&& model) = delete;  // the view would dangle

template <typename T>
struct StateT {
  T p_P_Pa{}, p_N_Pa{}, v_m_s{}, y_m{};
};
using State = StateT<double>;

// Horner evaluation of an ascending polynomial in p / 1e5 Pa. An empty polynomial is 0.
template <typename T>
T EvaluatePolynomial(std::span<const T> coefficients, const T& pressure_Pa) {
  const T x = pressure_Pa / T(kPascalPerBar);
  T result = T(0);
  for (auto it = coefficients.rbegin(); it != coefficients.rend(); ++it) result = result * x + *it;
  return result;
}

// psi(p, sgn w): psi_pos for w >= 0 (filling), psi_neg for w < 0 (emptying).
template <typename T>
T FlowGain(const FlowPolynomialsT<T>& flow, const T& input_V, const T& pressure_Pa) {
  return input_V >= T(0) ? EvaluatePolynomial(flow.psi_pos, pressure_Pa)
                         : EvaluatePolynomial(flow.psi_neg, pressure_Pa);
}

// Eq. 2: mass flow into a chamber at pressure p for the valve's own input w.
template <typename T>
T MassFlow(const FlowPolynomialsT<T>& flow, const T& input_V, const T& pressure_Pa) {
  return EvaluatePolynomial(flow.phi, pressure_Pa) + FlowGain(flow, input_V, pressure_Pa) * input_V;
}

template <typename T>
T VolumeP(const ActuatorParams<T>& a, const T& y_m) {
  return a.dead_volume_P_m3 + a.area_P_m2 * (a.stroke_m / T(2) + y_m);
}
template <typename T>
T VolumeN(const ActuatorParams<T>& a, const T& y_m) {
  return a.dead_volume_N_m3 + a.area_N_m2 * (a.stroke_m / T(2) - y_m);
}

// Eq. 1. `friction_N` is F_f (positive opposes positive v).
template <typename T>
StateT<T> Derivative(const ActuatorParams<T>& a, const T& u_V, const StateT<T>& x,
                     const T& friction_N) {
  const T krT = a.polytropic_k * a.r_J_per_kg_K * a.temperature_K;
  const T q_P = MassFlow(a.flow_P, u_V, x.p_P_Pa);
  const T q_N = MassFlow(a.flow_N, T(-u_V), x.p_N_Pa);
  StateT<T> d;
  d.p_P_Pa = krT / VolumeP(a, x.y_m) *
             (q_P - a.area_P_m2 * x.p_P_Pa * x.v_m_s / (a.r_J_per_kg_K * a.temperature_K));
  d.p_N_Pa = krT / VolumeN(a, x.y_m) *
             (q_N + a.area_N_m2 * x.p_N_Pa * x.v_m_s / (a.r_J_per_kg_K * a.temperature_K));
  d.v_m_s = (a.area_P_m2 * x.p_P_Pa - a.area_N_m2 * x.p_N_Pa - a.viscous_N_s_per_m * x.v_m_s -
             friction_N - a.external_force_N) /
            a.mass_kg;
  d.y_m = x.v_m_s;
  return d;
}

// The force that moves the carriage apart from friction: S_P p_P - S_N p_N - F_ext.
template <typename T>
T DriveForce(const ActuatorParams<T>& a, const StateT<T>& x) {
  return a.area_P_m2 * x.p_P_Pa - a.area_N_m2 * x.p_N_Pa - a.external_force_N;
}

// k1..k9 of eq. 3 at a state, for an input of sign `input_sign` (+1 or -1).
// k[0] is unused so that k[i] reads as the paper's k_i.
template <typename T>
struct PaperCoefficients {
  T k[10]{};
};

template <typename T>
PaperCoefficients<T> CoefficientsOf(const ActuatorParams<T>& a, const StateT<T>& x,
                                    int input_sign) {
  const T krT = a.polytropic_k * a.r_J_per_kg_K * a.temperature_K;
  const T w = T(input_sign >= 0 ? 1.0 : -1.0);
  PaperCoefficients<T> c;
  c.k[1] = krT * EvaluatePolynomial(a.flow_P.phi, x.p_P_Pa);
  c.k[2] = krT * FlowGain(a.flow_P, w, x.p_P_Pa);
  c.k[3] = -a.polytropic_k * a.area_P_m2;
  c.k[4] = krT * EvaluatePolynomial(a.flow_N.phi, x.p_N_Pa);
  c.k[5] = -krT * FlowGain(a.flow_N, T(-w), x.p_N_Pa);
  c.k[6] = a.polytropic_k * a.area_N_m2;
  c.k[7] = a.area_P_m2 / a.mass_kg;
  c.k[8] = -a.area_N_m2 / a.mass_kg;
  c.k[9] = -a.viscous_N_s_per_m / a.mass_kg;
  return c;
}

// Arithmetic on states for explicit integrators.
template <typename T>
StateT<T> operator+(const StateT<T>& a, const StateT<T>& b) {
  return {a.p_P_Pa + b.p_P_Pa, a.p_N_Pa + b.p_N_Pa, a.v_m_s + b.v_m_s, a.y_m + b.y_m};
}
template <typename T, typename S>
StateT<T> operator*(const S& h, const StateT<T>& a) {
  return {h * a.p_P_Pa, h * a.p_N_Pa, h * a.v_m_s, h * a.y_m};
}

extern template StateT<double> Derivative(const ActuatorParams<double>&, const double&,
                                          const StateT<double>&, const double&);
extern template PaperCoefficients<double> CoefficientsOf(const ActuatorParams<double>&,
                                                         const StateT<double>&, int);

}  // namespace pneumo::model
