#include "scaling.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "pneumo/model/actuator.hpp"
#include "pneumo/model/errors.hpp"

namespace pneumo::identify::detail {

Scaling MakeScaling(const model::Model& initial, double u_scale_V, int degree) {
  PNEUMO_CHECK(degree >= 1 && degree <= kMaxDegree);
  Scaling s;
  s.p_mid_Pa = 0.5 * (initial.supply_pressure_Pa + initial.exhaust_pressure_Pa);
  s.p_half_Pa = 0.5 * (initial.supply_pressure_Pa - initial.exhaust_pressure_Pa);
  s.q_scale_kg_per_s = initial.geometry.area_P_m2 * initial.supply_pressure_Pa *
                       s.velocity_scale_m_s / (initial.gas.r_J_per_kg_K * initial.gas.temperature_K);
  s.u_scale_V = u_scale_V;
  s.force_scale_N = initial.geometry.area_P_m2 * initial.supply_pressure_Pa;
  s.degree = degree;
  // z = alpha x + beta with x = p / 1e5: z^j = sum_m C(j, m) alpha^m beta^(j - m) x^m.
  const double alpha = model::kPascalPerBar / s.p_half_Pa;
  const double beta = -s.p_mid_Pa / s.p_half_Pa;
  for (int j = 0; j <= degree; ++j) {
    double binomial = 1.0;
    for (int m = 0; m <= j; ++m) {
      s.bar_from_z[m][j] = binomial * std::pow(alpha, m) * std::pow(beta, j - m);
      binomial = binomial * (j - m) / (m + 1);
    }
  }
  return s;
}

model::ChamberFlow ToBar(const Scaling& s, const double* a) {
  const int n = s.degree + 1;
  model::ChamberFlow flow;
  std::vector<double>* parts[3] = {&flow.phi_kg_per_s, &flow.psi_pos_kg_per_s_V,
                                   &flow.psi_neg_kg_per_s_V};
  for (int part = 0; part < 3; ++part) {
    parts[part]->assign(n, 0.0);
    for (int m = 0; m < n; ++m)
      for (int j = m; j < n; ++j)
        (*parts[part])[m] += s.bar_from_z[m][j] * a[part * n + j] * s.part_scale(part);
  }
  return flow;
}

std::vector<double> FromBar(const Scaling& s, const model::ChamberFlow& flow) {
  const int n = s.degree + 1;
  const int points = 41;
  std::vector<double> a(3 * n, 0.0);
  const std::vector<double>* parts[3] = {&flow.phi_kg_per_s, &flow.psi_pos_kg_per_s_V,
                                         &flow.psi_neg_kg_per_s_V};
  Eigen::MatrixXd A(points, n);
  Eigen::VectorXd b(points);
  for (int part = 0; part < 3; ++part) {
    for (int i = 0; i < points; ++i) {
      const double z = -1.0 + 2.0 * i / (points - 1);
      const double p = s.p_mid_Pa + z * s.p_half_Pa;
      for (int j = 0; j < n; ++j) A(i, j) = std::pow(z, j);
      b(i) = model::EvaluatePolynomial(std::span<const double>(*parts[part]), p) /
             s.part_scale(part);
    }
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
    for (int j = 0; j < n; ++j) a[part * n + j] = c(j);
  }
  return a;
}

}  // namespace pneumo::identify::detail
