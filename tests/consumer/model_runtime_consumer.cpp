// A user's program on pneumo::model and pneumo::runtime: reads the shipped files, evaluates the
// twisting law once by hand and runs one closed loop on the in-process bench (simulated time).
// Exits 1 naming the first check that fails; each expected value is derived in its comment.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pneumo/model/json_io.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/runtime/in_process_bench.hpp"
#include "pneumo/runtime/session.hpp"

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++failures;
}

}  // namespace

int main() {
  namespace model = pneumo::model;
  namespace runtime = pneumo::runtime;
  const std::string data = DATA_DIR;
  try {
    // The rod side sees the atmosphere on S_P - S_N: F_ext = p_atm (S_P - S_N) (params.hpp),
    // 1e5 Pa x (8.0425 - 4.9009) cm^2 = 31.42 N for the 32/20 mm cylinder.
    const model::Model nominal = model::ReadModel(data + "/nominal_model.json");
    const double f_ext = nominal.exhaust_pressure_Pa *
                         (nominal.geometry.area_P_m2 - nominal.geometry.area_N_m2);
    Check(std::abs(nominal.mechanics.external_force_N - f_ext) < 0.05,
          "nominal_model.json: F_ext " + std::to_string(nominal.mechanics.external_force_N) +
              " N = p_atm (S_P - S_N) = " + std::to_string(f_ext) + " N");

    // A quintic move of D = 0.1 m in T = 2 s peaks at 15 D / (8 T) = 0.09375 m/s at its middle,
    // t = 1 s (hold) + 1 s.
    const model::Trajectory gentle = model::ReadTrajectory(data + "/trajectory_gentle.json");
    Check(std::abs(gentle.duration_s() - 7.0) < 1e-12, "trajectory_gentle.json lasts 7 s");
    Check(std::abs(gentle.At(2.0).dy_m_s - 15.0 * 0.1 / (8.0 * 2.0)) < 1e-12,
          "trajectory_gentle.json: peak velocity 15 D / (8 T) at mid-move");

    // The law at rest 1 mm above a resting reference, first sample (ds = 0, so s ds <= 0):
    // s = lambda (y - y_ref) = 30 /s x 1 mm = 0.03 m/s, v_c = -alpha_m sgn(s) = -20 m/s^3,
    // u = (v_c - A0) / B0 clipped to +-u_max (eq. 12, 15, 18).
    const model::Gains gains = model::ReadGains(data + "/gains_hand_tuned.json");
    model::TwistingLaw law(gains);
    const model::State rest = model::RestState(gains.model, 0.001);
    const model::Measurement m{0.0, rest.p_P_Pa, rest.p_N_Pa, rest.y_m, 0.0, 0};
    const model::ReferencePoint ref{};
    const model::LawOutput out = law.Step(m, ref);
    Check(std::abs(out.s - 0.03) < 1e-12, "law: s = lambda (y - y_ref) = 0.03 m/s");
    Check(out.v_c == -gains.controller.alpha_m, "law: first sample uses -alpha_m sgn(s)");
    const model::DriftAndGain ab = model::NominalDriftAndGain(
        model::ParamsOf(gains.model), rest, ref, gains.controller.lambda_per_s, -1);
    const double u_max = gains.controller.u_max_V;
    const double u = std::fmax(-u_max, std::fmin(u_max, (out.v_c - ab.A0) / ab.B0));
    Check(out.u_V < 0.0 && std::abs(out.u_V - u) < 1e-9,
          "law: u = (v_c - A0) / B0 = " + std::to_string(out.u_V) + " V, towards the reference");

    // One run as pneumo-run --bench sim does it, on the nominal plant, from the trajectory's
    // start (no approach): 7 s / 4 ms = 1750 periods, 1751 samples with the first. The spec's
    // limits (data/spec_default.json): max |e| <= 3 mm, at the end of a hold <= 0.1 mm.
    model::ModelPlant plant(gains.model, model::ModelPlantOptions{});
    runtime::InProcessBenchOptions bench_options;
    bench_options.initial_position_m = gentle.initial_position_m();
    runtime::InProcessBench bench(&plant, bench_options);
    runtime::SessionOptions session;
    session.gate.allow_unverified = true;  // hand-tuned: no certificate, no validation block
    const runtime::RunReport report = runtime::RunSession(
        &bench, gains, "gains_hand_tuned.json", gentle, session, /*interrupt=*/nullptr);
    Check(report.stop == runtime::StopKind::kCompleted, "run: " + report.StopMessage());
    Check(report.stats.samples == 1751 && report.log.t_s.size() == 1751,
          "run: 1751 samples (" + std::to_string(report.stats.samples) + ")");
    Check(report.metrics.max_error_m < 0.003,
          "run: max |e| " + std::to_string(report.metrics.max_error_m * 1e3) + " mm < 3 mm");
    Check(std::abs(report.log.y_m.back() - gentle.At(7.0).y_m) < 1e-4,
          "run: ends within 0.1 mm of y_ref = -0.05 m");
  } catch (const std::exception& e) {
    std::printf("FAILED: %s\n", e.what());
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
