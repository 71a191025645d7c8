#include "pneumo/validate/closed_loop.hpp"

#include <cmath>

namespace pneumo::validate {

void Trace::Reserve(std::size_t n) {
  for (auto* v : {&t_s, &u_V, &p_P_Pa, &p_N_Pa, &y_m, &v_m_s, &y_ref_m, &true_y_m, &s}) v->reserve(n);
}
void Trace::Clear() {
  for (auto* v : {&t_s, &u_V, &p_P_Pa, &p_N_Pa, &y_m, &v_m_s, &y_ref_m, &true_y_m, &s}) v->clear();
}

ClosedLoopSimulator::ClosedLoopSimulator(const model::Trajectory& trajectory)
    : trajectory_(&trajectory), metrics_(trajectory) {}

ClosedLoopSimulator::ClosedLoopSimulator(const model::Trajectory& trajectory,
                                         const MetricsOptions& options)
    : trajectory_(&trajectory), metrics_(trajectory, options) {}

std::size_t ClosedLoopSimulator::samples(double sample_time_s) const {
  return static_cast<std::size_t>(std::floor(trajectory_->duration_s() / sample_time_s + 1e-9)) + 1;
}

RunResult ClosedLoopSimulator::Run(model::Plant* plant, model::TwistingLaw* law, Trace* trace) {
  const double Ts = law->settings().sample_time_s;
  const double lambda = law->settings().lambda_per_s;
  const std::size_t n = samples(Ts);
  plant->Reset(trajectory_->initial_position_m());
  law->Reset();
  metrics_.Reset(Ts);
  if (trace) trace->Clear(), trace->Reserve(n);
  RunResult result;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * Ts;  // the sample clock, free of accumulated drift
    const model::Measurement m = plant->Measure();
    const model::ReferencePoint ref = trajectory_->At(t);
    const model::LawOutput out = law->Step(m, ref);
    const model::State truth = plant->true_state();
    // The true sliding variable (eq. 12 on the true state), for the time to reach 2-sliding.
    const double s_true = truth.v_m_s - ref.dy_m_s + lambda * (truth.y_m - ref.y_m);
    metrics_.Add(t, truth.y_m, ref.y_m, out.u_V, out.saturated, s_true, truth.v_m_s - ref.dy_m_s);
    result.stopped_at_end_stop |= (m.status & model::kStatusEndStop) != 0;
    if (trace) {
      trace->t_s.push_back(t);
      trace->u_V.push_back(out.u_V);
      trace->p_P_Pa.push_back(m.p_P_Pa);
      trace->p_N_Pa.push_back(m.p_N_Pa);
      trace->y_m.push_back(m.y_m);
      trace->v_m_s.push_back(m.v_m_s);
      trace->y_ref_m.push_back(ref.y_m);
      trace->true_y_m.push_back(truth.y_m);
      trace->s.push_back(out.s);
    }
    plant->Advance(out.u_V, Ts);
  }
  result.metrics = metrics_.Finish(Ts);
  return result;
}

model::RigLog ToLog(const Trace& trace, double sample_time_s, const model::Model& plant_model) {
  model::RigLog log;
  log.rig = "pneumo simulate";
  log.mass_kg = plant_model.mechanics.mass_kg;
  log.supply_pressure_Pa = plant_model.supply_pressure_Pa;
  log.exhaust_pressure_Pa = plant_model.exhaust_pressure_Pa;
  log.temperature_K = plant_model.gas.temperature_K;
  log.sample_time_s = sample_time_s;
  log.t_s = trace.t_s;
  log.u_V = trace.u_V;
  log.p_P_Pa = trace.p_P_Pa;
  log.p_N_Pa = trace.p_N_Pa;
  log.y_m = trace.y_m;
  log.v_m_s = trace.v_m_s;
  log.y_ref_m = trace.y_ref_m;
  return log;
}

}  // namespace pneumo::validate
