#include "uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

#include "pneumo/model/actuator.hpp"
#include "signals.hpp"

namespace pneumo::identify::detail {
namespace {

double Finite(double x) { return std::isfinite(x) ? x : 0.0; }

}  // namespace

double PeakAbsPhi(const model::Model& m, int chamber) {
  const auto& phi = chamber == 0 ? m.flow.P.phi_kg_per_s : m.flow.N.phi_kg_per_s;
  double peak = 0.0;
  for (int i = 0; i <= 60; ++i) {
    const double p = m.exhaust_pressure_Pa + (m.supply_pressure_Pa - m.exhaust_pressure_Pa) * i / 60.0;
    peak = std::max(peak, std::abs(model::EvaluatePolynomial(std::span<const double>(phi), p)));
  }
  return peak;
}

model::UncertaintyBox DeriveBox(const model::Model& m, const std::vector<PreparedLog>& logs,
                                const std::vector<BenchData>& bench,
                                const std::vector<double>& masses_kg,
                                const std::vector<double>& mass_std_kg, double viscous_std,
                                double dry_std, const EquationErrorResult& ee, double u_max_V,
                                bool phi_absolute) {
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
  std::vector<double> phi_abs[2], phi_rel, psi_rel;
  const double phi_peak[2] = {PeakAbsPhi(m, 0), PeakAbsPhi(m, 1)};  // the relative bound's scale
  // A residual r of the flow at input w is charged to psi when |w| >= 0.2 u_max (relative to
  // |psi w|), to phi when |w| < 0.05 u_max (in kg/s: phi crosses zero, so an error relative to
  // phi itself means nothing near its root); in between it says nothing about either alone. Bench points are
  // static and nearly noise-free: their 95 % quantile is the envelope. A log's window carries
  // the noise of a pressure rate (`noise`, as large as phi itself): its model error is taken
  // as 2 x the RMS of r with the noise's variance removed, unbiased however small the error.
  // phi's error depends on the pressure (a leakage curve of the wrong shape): its log envelope is
  // taken per chamber and 1 bar band, and the bound is the largest band's, so that it holds at
  // every pressure the logs visit rather than on average over them.
  struct Moments { double sum_sq{}, noise_sq{}; std::size_t n{}; };
  constexpr std::size_t kBands = 101;  // 0 ... 100 bar (limits: pressures are at most 100 bar)
  Moments log_psi, log_phi_rel;
  std::vector<Moments> log_phi(2 * kBands);
  auto add = [&](int c, double p_Pa, double w_min, double w_max, double psi_w, double r,
                 double noise, bool bench_point) {
    double scale = 0.0;
    std::vector<double>* quantiles = nullptr;
    Moments* moments = nullptr;
    if (w_min * w_max > 0.0 && std::min(std::abs(w_min), std::abs(w_max)) >= 0.2 * u_max_V) {
      scale = psi_w, quantiles = &psi_rel, moments = &log_psi;
    } else if (std::max(std::abs(w_min), std::abs(w_max)) < 0.05 * u_max_V) {
      const auto band = static_cast<std::size_t>(std::clamp(p_Pa / 1e5, 0.0, kBands - 1.0));
      scale = 1.0, quantiles = &phi_abs[c], moments = &log_phi[c * kBands + band];
    }
    if (scale <= 0.0 || !std::isfinite(r)) return;
    if (quantiles != &psi_rel && phi_peak[c] > 0.0) {  // the relative bound's share of the same point
      if (bench_point) {
        phi_rel.push_back(std::abs(r) / phi_peak[c]);
      } else {
        log_phi_rel.sum_sq += (r / phi_peak[c]) * (r / phi_peak[c]);
        log_phi_rel.noise_sq += (noise / phi_peak[c]) * (noise / phi_peak[c]);
        ++log_phi_rel.n;
      }
    }
    if (bench_point) {
      quantiles->push_back(std::abs(r) / scale);
    } else {
      moments->sum_sq += (r / scale) * (r / scale);
      moments->noise_sq += (noise / scale) * (noise / scale);
      ++moments->n;
    }
  };
  // The interval form of the pressure equations (as in the equation error), averaged over 5
  // intervals so that the envelope is the model's error rather than the rate's noise. u changes
  // every sample in a closed-loop log: a window counts when its inputs stay in one class.
  constexpr int kAverage = 5;
  for (const auto& log : logs) {
    const auto& L = *log.log;
    const auto& g = m.geometry;
    const double rT = m.gas.r_J_per_kg_K * m.gas.temperature_K;
    for (std::size_t i0 = 0; i0 + kAverage < log.n; i0 += kAverage) {
      double qP = 0.0, qN = 0.0, mP = 0.0, mN = 0.0, sP = 0.0, sN = 0.0, T = 0.0, VPs = 0.0,
             VNs = 0.0, pPs = 0.0, pNs = 0.0;
      double w_min = L.u_V[i0], w_max = L.u_V[i0];
      for (std::size_t i = i0; i < i0 + kAverage; ++i) {
        const double w = L.u_V[i];
        w_min = std::min(w_min, w), w_max = std::max(w_max, w);
        const double h = L.t_s[i + 1] - L.t_s[i];
        const double y = 0.5 * (L.y_m[i] + L.y_m[i + 1]), v = 0.5 * (log.v[i] + log.v[i + 1]);
        const double pP = 0.5 * (log.p_P[i] + log.p_P[i + 1]), pN = 0.5 * (log.p_N[i] + log.p_N[i + 1]);
        const double VP = a.dead_volume_P_m3 + g.area_P_m2 * (0.5 * g.stroke_m + y);
        const double VN = a.dead_volume_N_m3 + g.area_N_m2 * (0.5 * g.stroke_m - y);
        qP += VP * (L.p_P_Pa[i + 1] - L.p_P_Pa[i]) / h / krT + g.area_P_m2 * pP * v / rT;
        qN += VN * (L.p_N_Pa[i + 1] - L.p_N_Pa[i]) / h / krT - g.area_N_m2 * pN * v / rT;
        T += h, VPs += VP, VNs += VN, pPs += pP, pNs += pN;
        mP += model::MassFlow(a.flow_P, w, pP);
        mN += model::MassFlow(a.flow_N, -w, pN);
        sP += std::abs(model::FlowGain(a.flow_P, w, pP) * w);
        sN += std::abs(model::FlowGain(a.flow_N, -w, pN) * w);
      }
      // The window's mean rate is nearly (p_end - p_start) / T: noise sqrt(2) sigma_p / T.
      const double rate_noise = std::sqrt(2.0) * log.sigma_p_Pa / T;
      add(0, pPs / kAverage, w_min, w_max, sP / kAverage, (qP - mP) / kAverage, VPs / kAverage * rate_noise / krT,
          false);
      add(1, pNs / kAverage, -w_max, -w_min, sN / kAverage, (qN - mN) / kAverage, VNs / kAverage * rate_noise / krT,
          false);
    }
  }
  // The bench's leakage residuals as a function of p, per chamber, for the interpolation margin.
  std::vector<std::pair<double, double>> null_points[2];
  double interpolation_margin[2] = {0.0, 0.0};
  for (const auto& b_data : bench)
    for (std::size_t i = 0; i < b_data.w_V.size(); ++i) {
      const auto& f = b_data.chamber == 0 ? a.flow_P : a.flow_N;
      const double w = b_data.w_V[i], p = b_data.p_Pa[i];
      const double r = b_data.qm_kg_per_s[i] - model::MassFlow(f, w, p);
      add(b_data.chamber, p, w, w, std::abs(model::FlowGain(f, w, p) * w), r, 0.0, true);
      if (std::abs(w) < 0.05 * u_max_V && std::isfinite(r)) null_points[b_data.chamber].push_back({p, r});
    }
  // Between two bench pressures the fit's error can exceed its value at either: by at most
  // h^2 / 8 max |r''| (linear interpolation's error bound), i.e. an eighth of the largest second
  // difference of r over evenly spaced points.
  for (int c = 0; c < 2; ++c) {
    auto& pts = null_points[c];
    std::sort(pts.begin(), pts.end());
    // One point per pressure (several near-null inputs or benches at one pressure: their mean),
    // so that the second difference is along p, not across inputs.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < pts.size();) {
      std::size_t j = i;
      double sum = 0.0;
      for (; j < pts.size() && pts[j].first - pts[i].first < 1.0; ++j) sum += pts[j].second;
      pts[kept++] = {pts[i].first, sum / static_cast<double>(j - i)};
      i = j;
    }
    pts.resize(kept);
    for (std::size_t i = 1; i + 1 < pts.size(); ++i)
      interpolation_margin[c] = std::max(
          interpolation_margin[c], std::abs(pts[i + 1].second - 2.0 * pts[i].second + pts[i - 1].second) / 8.0);
  }
  const auto from_logs = [](const Moments& mo) {
    return mo.n < 10 ? 0.0 : 2.0 * std::sqrt(std::max(0.0, (mo.sum_sq - mo.noise_sq) / static_cast<double>(mo.n)));
  };
  box.psi_rel = std::min(std::max(Quantile(psi_rel, 0.95), from_logs(log_psi)), 0.95);
  if (!phi_absolute) {
    // The former bound, still the default (README, identify): the same residuals relative to
    // the peak |phi|, applied by the box's readers relative to |phi(p)| itself.
    box.phi_rel = std::min(std::max(Quantile(phi_rel, 0.95), from_logs(log_phi_rel)), 0.95);
    return box;
  }
  // The leakage's error is an absolute bound (formats.md phi_abs_kg_per_s); no relative part is
  // claimed for it, since nothing in the data scales with phi.
  box.phi_rel = 0.0;
  // Per chamber, then the larger of the two (the box has one). A benched valve's leakage is
  // measured where it is defined, static at u = 0: the bench points are few (one per pressure)
  // and nearly exact, and their largest error (where a 95 % quantile would drop the worst
  // pressure) plus the interpolation margin is the bound. The logs' near-null residual also
  // carries what no static leakage represents (the spool's lag as u crosses null, the pressure
  // rate's filtering), so it bounds phi only where no bench does.
  box.phi_abs_kg_per_s = 0.0;
  for (int c = 0; c < 2; ++c) {
    double bound = 0.0;
    if (!phi_abs[c].empty()) {
      bound = Quantile(phi_abs[c], 1.0) + interpolation_margin[c];
    } else {
      // A band's noise-corrected RMS is itself noisy: bands of fewer than 100 windows join the pool.
      Moments pooled;
      std::size_t windows = 0;
      for (std::size_t k = 0; k < kBands; ++k) {
        const Moments& band = log_phi[c * kBands + k];
        windows += band.n;
        if (band.n >= 100) {
          bound = std::max(bound, from_logs(band));
        } else {
          pooled.sum_sq += band.sum_sq, pooled.noise_sq += band.noise_sq, pooled.n += band.n;
        }
      }
      bound = std::max(bound, from_logs(pooled));
      // Nothing tells this chamber's leakage: not 0, but what the default box allows at worst
      // (its relative phi bound on the peak |phi|).
      if (windows < 10) bound = model::UncertaintyBox{}.phi_rel * phi_peak[c];
    }
    box.phi_abs_kg_per_s = std::max(box.phi_abs_kg_per_s, bound);
  }
  return box;
}

double BreakawayRatio(const model::Model& m, const std::vector<PreparedLog>& logs,
                      const std::vector<double>& masses_kg) {
  constexpr std::size_t kAverage = 5;
  const auto& geo = m.geometry;
  const double F = std::max(m.mechanics.dry_friction_N, 1e-9), b = m.mechanics.viscous_N_s_per_m;
  std::vector<double> holding;
  for (std::size_t l = 0; l < logs.size() && l < masses_kg.size(); ++l) {
    const PreparedLog& log = logs[l];
    for (std::size_t i0 = 0; i0 + kAverage < log.n; i0 += kAverage) {
      double sum = 0.0;
      bool stuck = true;
      for (std::size_t i = i0; i < i0 + kAverage && stuck; ++i) {
        stuck = log.mode[i] == IntervalMode::kSlow;
        sum += geo.area_P_m2 * log.p_P[i] - geo.area_N_m2 * log.p_N[i] -
               m.mechanics.external_force_N - b * log.v[i] - masses_kg[l] * log.a[i];
      }
      if (stuck) holding.push_back(std::abs(sum / kAverage) / F);
    }
  }
  return holding.empty() ? 1.0 : std::max(1.0, Quantile(holding, 0.99));
}

}  // namespace pneumo::identify::detail
