#include "uncertainty.hpp"

#include <algorithm>
#include <cmath>

#include "pneumo/model/actuator.hpp"
#include "signals.hpp"

namespace pneumo::identify::detail {
namespace {

double Finite(double x) { return std::isfinite(x) ? x : 0.0; }

}  // namespace

model::UncertaintyBox DeriveBox(const model::Model& m, const std::vector<PreparedLog>& logs,
                                const std::vector<BenchData>& bench,
                                const std::vector<double>& masses_kg,
                                const std::vector<double>& mass_std_kg, double viscous_std,
                                double dry_std, const EquationErrorResult& ee, double u_max_V) {
  model::UncertaintyBox box;
  const double M = m.mechanics.mass_kg;
  double mass_rel = 0.0;
  for (std::size_t l = 0; l < masses_kg.size(); ++l)
    mass_rel = std::max(mass_rel, std::abs(masses_kg[l] - M) / M + 2.0 * Finite(mass_std_kg[l]) / M);
  box.mass_rel = std::min(mass_rel, 0.95);
  const double b = std::max(m.mechanics.viscous_N_s_per_m, 1e-9);
  const double F = std::max(m.mechanics.dry_friction_N, 1e-9);
  double vis = 2.0 * Finite(viscous_std) / b, dry = 2.0 * Finite(dry_std) / F;
  if (ee.viscous_per_log.size() > 1)
    for (std::size_t l = 0; l < ee.viscous_per_log.size(); ++l) {
      vis = std::max(vis, std::abs(ee.viscous_per_log[l] - b) / b);
      dry = std::max(dry, std::abs(ee.dry_friction_per_log[l] - F) / F);
    }
  // The friction the data show, not only the estimate's spread: on sliding stretches of each
  // log, the force the identified mechanics leave over, sgn(v) (S_P p_P - S_N p_N - F_ext - b v
  // - M a), averaged over kFrictionAverage intervals of one direction. Its 95 % envelope around
  // F_dry covers what one Coulomb level misses (breakaway, Stribeck, friction that varies).
  constexpr std::size_t kFrictionAverage = 5;
  std::vector<double> friction_rel;
  const auto& geo = m.geometry;
  for (std::size_t l = 0; l < logs.size() && l < masses_kg.size(); ++l) {
    const PreparedLog& log = logs[l];
    for (std::size_t i0 = 0; i0 + kFrictionAverage < log.n; i0 += kFrictionAverage) {
      const IntervalMode mode = log.mode[i0];
      if (mode == IntervalMode::kSlow) continue;
      double sum = 0.0;
      bool same = true;
      for (std::size_t i = i0; i < i0 + kFrictionAverage && same; ++i) {
        same = log.mode[i] == mode;
        const double drive = geo.area_P_m2 * log.p_P[i] - geo.area_N_m2 * log.p_N[i] -
                             m.mechanics.external_force_N - b * log.v[i] - masses_kg[l] * log.a[i];
        sum += mode == IntervalMode::kForward ? drive : -drive;
      }
      if (same) friction_rel.push_back(std::abs(sum / kFrictionAverage - F) / F);
    }
  }
  if (!friction_rel.empty()) dry = std::max(dry, Quantile(friction_rel, 0.95));
  box.viscous_rel = std::min(vis, 0.95);
  box.dry_friction_rel = std::min(dry, 0.95);

  const model::ActuatorParams<double> a = model::ParamsOf(m);
  const double krT = m.gas.polytropic_k * m.gas.r_J_per_kg_K * m.gas.temperature_K;
  std::vector<double> phi_rel, psi_rel;
  double phi_peak[2] = {0.0, 0.0};
  for (int c = 0; c < 2; ++c) {
    const auto& f = c == 0 ? a.flow_P : a.flow_N;
    for (int i = 0; i <= 60; ++i) {
      const double p = m.exhaust_pressure_Pa +
                       (m.supply_pressure_Pa - m.exhaust_pressure_Pa) * i / 60.0;
      phi_peak[c] = std::max(phi_peak[c], std::abs(model::EvaluatePolynomial(f.phi, p)));
    }
  }
  auto add = [&](int c, double w, double p, double q_measured) {
    const auto& f = c == 0 ? a.flow_P : a.flow_N;
    const double q_model = model::MassFlow(f, w, p);
    if (std::abs(w) >= 0.2 * u_max_V) {
      const double psi_w = std::abs(model::FlowGain(f, w, p) * w);
      if (psi_w > 0.0) psi_rel.push_back(std::abs(q_measured - q_model) / psi_w);
    } else if (std::abs(w) < 0.05 * u_max_V && phi_peak[c] > 0.0) {
      phi_rel.push_back(std::abs(q_measured - q_model) / phi_peak[c]);
    }
  };
  // The interval form of the pressure equations (as in the equation error), smoothed over 5
  // intervals so that the envelope is the model's error rather than the rate's noise.
  constexpr int kAverage = 5;
  for (const auto& log : logs) {
    const auto& L = *log.log;
    const auto& g = m.geometry;
    const double rT = m.gas.r_J_per_kg_K * m.gas.temperature_K;
    for (std::size_t i0 = 0; i0 + kAverage < log.n; i0 += kAverage) {
      double qP = 0.0, qN = 0.0, mP = 0.0, mN = 0.0;
      bool same_u = true;
      for (std::size_t i = i0; i < i0 + kAverage; ++i) {
        same_u &= L.u_V[i] == L.u_V[i0];
        const double h = L.t_s[i + 1] - L.t_s[i];
        const double y = 0.5 * (L.y_m[i] + L.y_m[i + 1]), v = 0.5 * (log.v[i] + log.v[i + 1]);
        const double pP = 0.5 * (log.p_P[i] + log.p_P[i + 1]), pN = 0.5 * (log.p_N[i] + log.p_N[i + 1]);
        const double VP = a.dead_volume_P_m3 + g.area_P_m2 * (0.5 * g.stroke_m + y);
        const double VN = a.dead_volume_N_m3 + g.area_N_m2 * (0.5 * g.stroke_m - y);
        qP += VP * (L.p_P_Pa[i + 1] - L.p_P_Pa[i]) / h / krT + g.area_P_m2 * pP * v / rT;
        qN += VN * (L.p_N_Pa[i + 1] - L.p_N_Pa[i]) / h / krT - g.area_N_m2 * pN * v / rT;
        mP += model::MassFlow(a.flow_P, L.u_V[i], pP);
        mN += model::MassFlow(a.flow_N, -L.u_V[i], pN);
      }
      if (!same_u) continue;  // one input per average, so that |w| classifies it
      const double pP = log.p_P[i0], pN = log.p_N[i0];
      add(0, L.u_V[i0], pP, model::MassFlow(a.flow_P, L.u_V[i0], pP) + (qP - mP) / kAverage);
      add(1, -L.u_V[i0], pN, model::MassFlow(a.flow_N, -L.u_V[i0], pN) + (qN - mN) / kAverage);
    }
  }
  for (const auto& b_data : bench)
    for (std::size_t i = 0; i < b_data.w_V.size(); ++i)
      add(b_data.chamber, b_data.w_V[i], b_data.p_Pa[i], b_data.qm_kg_per_s[i]);
  box.phi_rel = std::min(Quantile(phi_rel, 0.95), 0.95);
  box.psi_rel = std::min(Quantile(psi_rel, 0.95), 0.95);
  return box;
}

}  // namespace pneumo::identify::detail
