// Scales of the fit, all derived from the initial model's geometry and supply pressure (never
// from one particular rig), and the flow polynomial basis (private).
//
// Inside the fit a flow polynomial is sum_j a_j z^j with z = (p - p_mid) / p_half in [-1, 1]
// over [exhaust, supply] and dimensionless a_j: phi = q_scale sum a_j z^j,
// psi = (q_scale / u_scale) sum a_j z^j. `pneumo.model/1` wants ascending powers of p / 1e5 Pa;
// ToBar() is the exact change of variable.
#pragma once

#include <array>
#include <vector>

#include "pneumo/model/params.hpp"

namespace pneumo::identify::detail {

inline constexpr int kMaxDegree = 5;
inline constexpr int kMaxCoefficients = kMaxDegree + 1;

// Flow coefficients of one chamber in the z basis: [phi 0..d, psi_pos 0..d, psi_neg 0..d].
enum FlowPart { kPhi = 0, kPsiPos = 1, kPsiNeg = 2 };

struct Scaling {
  double p_mid_Pa{}, p_half_Pa{};
  double q_scale_kg_per_s{};  // S_P p_supply (1 m/s) / (r T): the flow that fills P at 1 m/s
  double u_scale_V{};         // largest |u| in the logs
  double force_scale_N{};     // S_P p_supply
  double velocity_scale_m_s{1.0};
  int degree{};
  // bar_from_z[m][j]: coefficient of (p/1e5)^m contributed by z^j.
  std::array<std::array<double, kMaxCoefficients>, kMaxCoefficients> bar_from_z{};

  double z(double p_Pa) const { return (p_Pa - p_mid_Pa) / p_half_Pa; }
  double part_scale(int part) const {
    return part == kPhi ? q_scale_kg_per_s : q_scale_kg_per_s / u_scale_V;
  }
};

Scaling MakeScaling(const model::Model& initial, double u_scale_V, int degree);

// z-basis coefficients of one chamber (3 (degree + 1) values) -> the model's bar polynomials.
model::ChamberFlow ToBar(const Scaling& s, const double* z_coefficients);
// The inverse for a model's polynomials (truncated or zero-padded to the scaling's degree by a
// least-squares fit on [exhaust, supply]).
std::vector<double> FromBar(const Scaling& s, const model::ChamberFlow& flow);

}  // namespace pneumo::identify::detail
