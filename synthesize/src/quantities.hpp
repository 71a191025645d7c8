// Private: eq. 14-17 in closed form, written once for double (the lower side) and Interval (the
// certified side). The variables of the branch and bound are the state, R = dddy_ref + lambda
// ddy_ref (A depends on the reference only through R), the true mass M and viscous coefficient b.
// The other uncertain quantities enter A_bar affinely and symmetrically, so their worst case is
// taken exactly in closed form:
//
//   A_bar = Core + mu dP gP - mu dN gN - (lambda - b mu) mu F_f - mu F_f' - nu E A0
//   Core  = mu [ -lambda v (b - b0) - Fd (b/M - b0/M0) + v (b^2/M - b0^2/M0) ] + (nu - 1) R
//
// with mu = 1/M, nu = M0/M, Fd = S_P p_P - S_N p_N - F_ext, gX = S_X k r T phi_X / V_X,
// E = (eP a + eN c) / (a + c), a = S_P psi_P / V_P, c = S_N psi_N / V_N (the psi of the sign of u).
// The nominal pneumatic terms cancel exactly between A and (B/B0) A0. Hence
//
//   sup |A_bar| = |Core| + mu r_phi (|gP| + |gN|) + mu a_phi k r T (S_P / V_P + S_N / V_N)
//                 + |lambda - b mu| mu F_f,max + mu rate
//                 + nu r_psi q |A0|,       q = (|a| + |c|) / (a + c)  (= 1 when psi > 0)
// (a_phi: the box's absolute leakage bound phi_abs_kg_per_s, which shifts gX by S_X k r T a / V_X).
//   B_bar       = nu (1 + E) in nu [1 - r_psi q, 1 + r_psi q].
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "interval.hpp"
#include "polynomial.hpp"
#include "pneumo/model/actuator.hpp"
#include "pneumo/model/box.hpp"
#include "pneumo/model/params.hpp"

namespace pneumo::synthesize::detail {

enum Dim : int { kPP = 0, kPN, kY, kV, kR, kMass, kVisc, kDims };

template <typename T>
using Vars = std::array<T, kDims>;

inline double Abs(double x) { return std::abs(x); }
inline Interval Abs(const Interval& x) { return boost::numeric::abs(x); }
inline double Max(double a, double b) { return std::max(a, b); }
inline Interval Max(const Interval& a, const Interval& b) { return boost::numeric::max(a, b); }
inline double Lower(double x) { return x; }
inline double Lower(const Interval& x) { return x.lower(); }
inline double Upper(double x) { return x; }
inline double Upper(const Interval& x) { return x.upper(); }

// The constants of the model and the (scaled) box, in scalar type T.
template <typename T>
struct Constants {
  T S_P, S_N, V_P0, V_N0, half_stroke, k, krT;
  T M0, b0, F_ext, friction_max, rate;
  T r_phi, r_psi, a_phi;
  Polynomial<T> phi_P, phi_N, psi_P_pos, psi_P_neg, psi_N_pos, psi_N_neg;
};

// The polynomial tables of the interval side cover [p_lo_Pa, p_hi_Pa] (default: exhaust to supply).
template <typename T>
Constants<T> MakeConstants(const model::Model& m, const model::UncertaintyBox& box,
                           double fraction, double p_lo_Pa = 0.0, double p_hi_Pa = 0.0) {
  if (!(p_hi_Pa > p_lo_Pa)) p_lo_Pa = m.exhaust_pressure_Pa, p_hi_Pa = m.supply_pressure_Pa;
  Constants<T> c;
  c.S_P = T(m.geometry.area_P_m2);
  c.S_N = T(m.geometry.area_N_m2);
  c.V_P0 = T(m.geometry.dead_volume_P_m3);
  c.V_N0 = T(m.geometry.dead_volume_N_m3);
  c.half_stroke = T(m.geometry.stroke_m) / T(2.0);
  c.k = T(m.gas.polytropic_k);
  c.krT = c.k * T(m.gas.r_J_per_kg_K) * T(m.gas.temperature_K);
  c.M0 = T(m.mechanics.mass_kg);
  c.b0 = T(m.mechanics.viscous_N_s_per_m);
  c.F_ext = T(m.mechanics.external_force_N);
  c.friction_max = (T(1.0) + T(fraction) * T(box.dry_friction_rel)) * T(m.mechanics.dry_friction_N);
  c.rate = T(fraction) * T(box.dry_friction_rate_N_per_s);
  c.r_phi = T(fraction) * T(box.phi_rel);
  c.r_psi = T(fraction) * T(box.psi_rel);
  c.a_phi = T(fraction) * T(box.phi_abs_kg_per_s);
  c.phi_P = Polynomial<T>(m.flow.P.phi_kg_per_s, p_lo_Pa, p_hi_Pa);
  c.phi_N = Polynomial<T>(m.flow.N.phi_kg_per_s, p_lo_Pa, p_hi_Pa);
  c.psi_P_pos = Polynomial<T>(m.flow.P.psi_pos_kg_per_s_V, p_lo_Pa, p_hi_Pa);
  c.psi_P_neg = Polynomial<T>(m.flow.P.psi_neg_kg_per_s_V, p_lo_Pa, p_hi_Pa);
  c.psi_N_pos = Polynomial<T>(m.flow.N.psi_pos_kg_per_s_V, p_lo_Pa, p_hi_Pa);
  c.psi_N_neg = Polynomial<T>(m.flow.N.psi_neg_kg_per_s_V, p_lo_Pa, p_hi_Pa);
  return c;
}

// The terms shared by every quantity at one point (or box) of the state.
template <typename T>
struct StateTerms {
  T V_P, V_N, A0;
  // a, c of the header for u > 0 and u < 0.
  T a_pos, c_pos, a_neg, c_neg;
  T gP, gN, Fd;
};

template <typename T>
StateTerms<T> TermsAt(const Constants<T>& c, const Vars<T>& x, const T& lambda) {
  StateTerms<T> t;
  const T& pP = x[kPP];
  const T& pN = x[kPN];
  const T& v = x[kV];
  t.V_P = c.V_P0 + c.S_P * (c.half_stroke + x[kY]);
  t.V_N = c.V_N0 + c.S_N * (c.half_stroke - x[kY]);
  t.gP = c.S_P * c.krT * c.phi_P(pP) / t.V_P;
  t.gN = c.S_N * c.krT * c.phi_N(pN) / t.V_N;
  const T P0 = t.gP - t.gN - c.k * v * (c.S_P * c.S_P * pP / t.V_P + c.S_N * c.S_N * pN / t.V_N);
  t.Fd = c.S_P * pP - c.S_N * pN - c.F_ext;
  const T mu0 = T(1.0) / c.M0;
  t.A0 = mu0 * P0 + (lambda - c.b0 * mu0) * mu0 * (t.Fd - c.b0 * v) - x[kR];
  // u > 0 fills P (psi_pos of P) and empties N (psi_neg of N); u < 0 the other way round.
  t.a_pos = c.S_P * c.psi_P_pos(pP) / t.V_P;
  t.c_pos = c.S_N * c.psi_N_neg(pN) / t.V_N;
  t.a_neg = c.S_P * c.psi_P_neg(pP) / t.V_P;
  t.c_neg = c.S_N * c.psi_N_pos(pN) / t.V_N;
  return t;
}

// q = (|a| + |c|) / (a + c), or +inf when a + c may be <= 0 (B0 not positive: no bound).
template <typename T>
double QUpper(const T& a, const T& c) {
  const T sum = a + c;
  if (!(Lower(sum) > 0.0)) return std::numeric_limits<double>::infinity();
  if (Lower(a) >= 0.0 && Lower(c) >= 0.0) return 1.0;
  return Upper((Abs(a) + Abs(c)) / sum);
}
inline double QUpper(double a, double c) {
  const double sum = a + c;
  if (!(sum > 0.0)) return std::numeric_limits<double>::infinity();
  return (std::abs(a) + std::abs(c)) / sum;
}

// sup |A_bar| over the affine variables and both signs of u (upper end for an Interval).
template <typename T>
double SupAbsAbar(const Constants<T>& c, const Vars<T>& x, const T& lambda) {
  const StateTerms<T> t = TermsAt(c, x, lambda);
  const T& M = x[kMass];
  const T& b = x[kVisc];
  const T& v = x[kV];
  const T mu = T(1.0) / M;
  const T nu = c.M0 / M;
  const T core = mu * (-(lambda * v * (b - c.b0)) - t.Fd * (b / M - c.b0 / c.M0) +
                       v * (b * b / M - c.b0 * c.b0 / c.M0)) +
                 (nu - T(1.0)) * x[kR];
  const T rest = Abs(core) + mu * c.r_phi * (Abs(t.gP) + Abs(t.gN)) +
                 mu * c.a_phi * c.krT * (c.S_P / t.V_P + c.S_N / t.V_N) +
                 Abs(lambda - b * mu) * mu * c.friction_max + mu * c.rate;
  const double q = std::max(QUpper(t.a_pos, t.c_pos), QUpper(t.a_neg, t.c_neg));
  if (!std::isfinite(q)) return std::numeric_limits<double>::infinity();
  return Upper(rest + nu * c.r_psi * T(q) * Abs(t.A0));
}

// B_bar extremes over e and both signs of u: returns {min, max} (outer ends for an Interval).
template <typename T>
std::array<double, 2> BbarRange(const Constants<T>& c, const Vars<T>& x) {
  const T zero_lambda(0.0);
  const StateTerms<T> t = TermsAt(c, x, zero_lambda);
  const double q = std::max(QUpper(t.a_pos, t.c_pos), QUpper(t.a_neg, t.c_neg));
  if (!std::isfinite(q)) {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  const T nu = c.M0 / x[kMass];
  return {Lower(nu * (T(1.0) - c.r_psi * T(q))), Upper(nu * (T(1.0) + c.r_psi * T(q)))};
}

// B0 for one sign of u (the nominal gain the law inverts).
template <typename T>
T NominalGain(const Constants<T>& c, const StateTerms<T>& t, int sign) {
  return c.krT / c.M0 * (sign > 0 ? t.a_pos + t.c_pos : t.a_neg + t.c_neg);
}

// max over sgn u of max(0, alpha_M - sgn(u) A0) / B0(sgn u): the largest |u| the law asks for.
template <typename T>
double UPeak(const Constants<T>& c, const Vars<T>& x, const T& lambda, const T& alpha_M) {
  const StateTerms<T> t = TermsAt(c, x, lambda);
  double worst = -std::numeric_limits<double>::infinity();
  for (int sign : {+1, -1}) {
    const T B0 = NominalGain(c, t, sign);
    if (!(Lower(B0) > 0.0)) return std::numeric_limits<double>::infinity();
    const T demand = Max(T(0.0), alpha_M - T(double(sign)) * t.A0);
    worst = std::max(worst, Upper(demand / B0));
  }
  return worst;
}

}  // namespace pneumo::synthesize::detail
