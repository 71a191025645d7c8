#include "simulate.hpp"

#include <algorithm>
#include <cmath>

#include "pneumo/model/actuator.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/model/stick_slip.hpp"
#include "signals.hpp"

namespace pneumo::identify::detail {

std::vector<unsigned char> Substeps(const PreparedLog& log, const model::Model& m,
                                    double max_step_s) {
  const model::ActuatorParams<double> a = model::ParamsOf(m);
  const double krT = m.gas.polytropic_k * m.gas.r_J_per_kg_K * m.gas.temperature_K;
  const auto& g = m.geometry;
  std::vector<unsigned char> out(log.n > 0 ? log.n - 1 : 0, 1);
  for (std::size_t i = 0; i + 1 < log.n; ++i) {
    const double h = log.log->t_s[i + 1] - log.log->t_s[i];
    const double u = log.log->u_V[i];
    double lambda = 0.0;
    for (int c = 0; c < 2; ++c) {
      const auto& f = c == 0 ? a.flow_P : a.flow_N;
      const double p = c == 0 ? log.p_P[i] : log.p_N[i];
      const double w = c == 0 ? u : -u;
      const double S = c == 0 ? g.area_P_m2 : g.area_N_m2;
      const double V = std::max(c == 0 ? model::VolumeP(a, log.y[i]) : model::VolumeN(a, log.y[i]),
                                1e-3 * S * g.stroke_m);
      const double dp = 1e-3 * m.supply_pressure_Pa;
      const double dq = (model::MassFlow(f, w, p + dp) - model::MassFlow(f, w, p - dp)) / (2 * dp);
      lambda = std::max(lambda, krT * std::abs(dq) / V + m.gas.polytropic_k * S * std::abs(log.v[i]) / V);
    }
    const double VP = std::max(model::VolumeP(a, log.y[i]), 1e-3 * g.area_P_m2 * g.stroke_m);
    const double VN = std::max(model::VolumeN(a, log.y[i]), 1e-3 * g.area_N_m2 * g.stroke_m);
    const double K = m.gas.polytropic_k * (log.p_P[i] * g.area_P_m2 * g.area_P_m2 / VP +
                                           log.p_N[i] * g.area_N_m2 * g.area_N_m2 / VN);
    lambda = std::max(lambda, std::sqrt(K / m.mechanics.mass_kg));
    const double steps = std::max(std::ceil(h / max_step_s - 1e-9), std::ceil(h * lambda));
    out[i] = static_cast<unsigned char>(std::clamp(steps, 1.0, 64.0));
  }
  return out;
}

void SimulateDrivenPressures(const model::Model& m, const PreparedLog& log, double step_s,
                             std::vector<double>* p_P, std::vector<double>* p_N) {
  const model::RigLog& L = *log.log;
  const model::ActuatorParams<double> a = model::ParamsOf(m);
  p_P->assign(log.n, 0.0);
  p_N->assign(log.n, 0.0);
  model::State x{L.p_P_Pa[0], L.p_N_Pa[0], 0.0, 0.0};
  const double lo = 1e-3 * m.supply_pressure_Pa, hi = 2.0 * m.supply_pressure_Pa;
  const std::vector<unsigned char> substeps = Substeps(log, m, step_s);
  for (std::size_t i = 0; i < log.n; ++i) {
    (*p_P)[i] = x.p_P_Pa, (*p_N)[i] = x.p_N_Pa;
    if (i + 1 == log.n) break;
    const double h = L.t_s[i + 1] - L.t_s[i];
    const int sub = substeps[i];
    const double hs = h / sub;
    auto rate = [&](const model::State& s, double theta) {
      const DrivenMotion mo = DrivenMotionAt(log, i, theta);
      model::State d =
          model::Derivative(a, L.u_V[i], model::State{s.p_P_Pa, s.p_N_Pa, mo.v_m_s, mo.y_m}, 0.0);
      d.v_m_s = 0.0, d.y_m = 0.0;
      return d;
    };
    x = Rk4AcrossInterval(x, sub, hs, rate);
    // A bad model may diverge: keep the figures finite (and bad) rather than NaN.
    x.p_P_Pa = std::isfinite(x.p_P_Pa) ? std::clamp(x.p_P_Pa, lo, hi) : hi;
    x.p_N_Pa = std::isfinite(x.p_N_Pa) ? std::clamp(x.p_N_Pa, lo, hi) : hi;
  }
}

double PositionPredictionFit(const model::Model& m, double mass_kg, const PreparedLog& log,
                             double horizon_s, double step_s) {
  const model::RigLog& L = *log.log;
  model::Model with_mass = m;
  with_mass.mechanics.mass_kg = mass_kg;
  const model::ActuatorParams<double> a = model::ParamsOf(with_mass);
  const int N = std::max(1, static_cast<int>(std::lround(horizon_s / log.sample_time_s)));
  const int stride = std::max(1, N / 4);
  std::vector<double> measured, predicted;
  const double still = 0.25 * log.sliding_threshold_m_s;
  for (int i0 = 0; i0 + N < static_cast<int>(log.n); i0 += stride) {
    model::State x{L.p_P_Pa[i0], L.p_N_Pa[i0], log.v[i0], L.y_m[i0]};
    // Nearly at rest, it is stuck only if friction can hold it: a carriage that has just broken
    // away keeps its (small) velocity.
    const bool held = std::abs(model::DriveForce(a, x)) <= m.mechanics.dry_friction_N;
    model::Motion motion = model::Motion::kStuck;
    if (x.v_m_s > still || (!held && x.v_m_s > 0.0)) motion = model::Motion::kForward;
    if (x.v_m_s < -still || (!held && x.v_m_s < 0.0)) motion = model::Motion::kBackward;
    if (motion == model::Motion::kStuck) x.v_m_s = 0.0;
    for (int i = i0; i < i0 + N; ++i) {
      const model::ModelPlant::System sys{&a, m.mechanics.dry_friction_N, m.mechanics.dry_friction_N, L.u_V[i],
                                          m.geometry.stroke_m};
      model::IntegrateStickSlip(sys, L.t_s[i + 1] - L.t_s[i], step_s, &x, &motion);
    }
    measured.push_back(L.y_m[i0 + N]);
    predicted.push_back(std::isfinite(x.y_m) ? x.y_m : 0.0);
  }
  return FitPercent(measured, predicted);
}

}  // namespace pneumo::identify::detail
