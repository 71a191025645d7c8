#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "pneumo/rig/experiments.hpp"

namespace pneumo::rig {
namespace {

constexpr int kDegree = 5;
constexpr int kPoints = 121;
constexpr double kLowBar = 1.0;
constexpr double kHighBar = 7.0;

struct Fit {
  std::vector<double> coefficients;  // ascending in p / 1e5 Pa
  double max_abs_error{};
};

// Least squares of a degree-5 polynomial in p [bar] to f over [1, 7] bar.
Fit FitPolynomial(const std::function<double(double)>& f) {
  Eigen::MatrixXd a(kPoints, kDegree + 1);
  Eigen::VectorXd b(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    const double bar = kLowBar + (kHighBar - kLowBar) * i / (kPoints - 1);
    double power = 1.0;
    for (int d = 0; d <= kDegree; ++d, power *= bar) a(i, d) = power;
    b(i) = f(bar * model::kPascalPerBar);
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  Fit fit;
  fit.coefficients.assign(c.data(), c.data() + c.size());
  fit.max_abs_error = (a * c - b).cwiseAbs().maxCoeff();
  return fit;
}

nlohmann::json FitChamber(const RigParams& params, Chamber chamber, model::ChamberFlow* out) {
  const double u_max = ValveOf(params, chamber).u_max_V;
  const auto q = [&](double w, double p) { return ChamberMassFlow(params, chamber, w, p); };
  const Fit phi = FitPolynomial([&](double p) { return q(0.0, p); });
  const Fit psi_pos = FitPolynomial([&](double p) { return (q(u_max, p) - q(0.0, p)) / u_max; });
  const Fit psi_neg = FitPolynomial([&](double p) { return (q(0.0, p) - q(-u_max, p)) / u_max; });
  out->phi_kg_per_s = phi.coefficients;
  out->psi_pos_kg_per_s_V = psi_pos.coefficients;
  out->psi_neg_kg_per_s_V = psi_neg.coefficients;
  return {{"phi_max_abs_error_kg_per_s", phi.max_abs_error},
          {"psi_pos_max_abs_error_kg_per_s_V", psi_pos.max_abs_error},
          {"psi_neg_max_abs_error_kg_per_s_V", psi_neg.max_abs_error}};
}

}  // namespace

model::Model NominalModelOf(const RigParams& params) {
  model::Model m;
  m.geometry = params.geometry;
  m.gas = params.gas;
  m.mechanics.mass_kg = params.mass_kg;
  m.mechanics.viscous_N_s_per_m = params.friction.viscous_N_s_per_m;
  m.mechanics.dry_friction_N = params.friction.coulomb_N;
  m.mechanics.external_force_N = params.external_force_N();
  m.supply_pressure_Pa = params.supply_pressure_Pa;
  m.exhaust_pressure_Pa = params.exhaust_pressure_Pa;
  m.fit = {{"method",
            "datasheet: least squares of degree-5 polynomials in p [bar] to the rig's ISO 6358 "
            "static characteristic, 121 points over [1, 7] bar"},
           {"P", FitChamber(params, Chamber::kP, &m.flow.P)},
           {"N", FitChamber(params, Chamber::kN, &m.flow.N)}};
  m.provenance = {{"generator", "pneumo::rig::NominalModelOf"}, {"rig", ToJson(params)}};
  return m;
}

}  // namespace pneumo::rig
