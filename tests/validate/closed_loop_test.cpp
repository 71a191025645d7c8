// Closed-loop runs of the law on the nominal-model plant.
#include "pneumo/validate/closed_loop.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "pneumo/model/model_plant.hpp"
#include "support/paper_model.hpp"

namespace pneumo::validate {
namespace {

model::Gains Gains(double alpha_m, double alpha_M, double lambda) {
  model::Gains g;
  g.controller = {"twisting", alpha_m, alpha_M, lambda, 0.004, 10.0};
  g.model = test::PaperModel();
  return g;
}

Metrics RunOnce(const model::Gains& gains, const model::Model& truth, double max_step_s,
            bool ideal, std::uint64_t seed = 1) {
  model::ModelPlantOptions options;
  options.max_step_s = max_step_s;
  options.sensors.ideal = ideal;
  options.seed = seed;
  model::ModelPlant plant(truth, options);
  model::TwistingLaw law(gains);
  const model::Trajectory trajectory = model::PaperTrajectory();
  ClosedLoopSimulator simulator(trajectory);
  return simulator.Run(&plant, &law).metrics;
}

TEST(ClosedLoop, TracksThePaperTrajectoryOnTheNominalModel) {
  const model::Gains g = Gains(20, 80, 30);
  const Metrics m = RunOnce(g, g.model, 1e-3, /*ideal=*/false);
  // The paper reports 2.12 mm max and 86 um steady state on the real rig; on its own nominal
  // model the law must do at least as well.
  EXPECT_LT(m.max_error_m, 2.12e-3);
  EXPECT_LT(m.steady_state_error_m, 86e-6);
  // 3 holds of 1 s + 2 moves of 0.78125 s = 4.5625 s: samples at 0, 4 ms, ..., 4.56 s.
  EXPECT_EQ(m.samples, 1141u);
}

TEST(ClosedLoop, GainsFarBelowTheBoundsFailToTrack) {
  // alpha_m = 1 m/s^3 cannot dominate the dry friction (20 N / 32 kg -> jerk terms >> 1):
  // the simulation must show it, not hide it.
  const model::Gains g = Gains(1, 4, 30);
  const Metrics m = RunOnce(g, g.model, 1e-3, /*ideal=*/false);
  EXPECT_GT(m.max_error_m, 10e-3);
}

TEST(ClosedLoop, MetricsAgreeWithAFinerIntegrationStep) {
  // Same run at the default 1 ms and at 1/8 ms: the sampled law sees slightly different states,
  // so switching instants may move by a sample; the metrics must still agree closely.
  const model::Gains g = Gains(20, 80, 30);
  model::Model truth = g.model;
  truth.mechanics.mass_kg = 40.0;
  const Metrics coarse = RunOnce(g, truth, 1e-3, true), fine = RunOnce(g, truth, 1e-3 / 8, true);
  EXPECT_NEAR(coarse.max_error_m, fine.max_error_m, 0.05 * fine.max_error_m);
  EXPECT_NEAR(coarse.rms_error_m, fine.rms_error_m, 0.05 * fine.rms_error_m);
  EXPECT_NEAR(coarse.steady_state_error_m, fine.steady_state_error_m, 5e-6);
}

TEST(ClosedLoop, SameSeedSameResultOtherSeedOtherNoise) {
  const model::Gains g = Gains(20, 80, 30);
  const Metrics a = RunOnce(g, g.model, 1e-3, false, 5), b = RunOnce(g, g.model, 1e-3, false, 5),
                c = RunOnce(g, g.model, 1e-3, false, 6);
  EXPECT_EQ(a.max_error_m, b.max_error_m);
  EXPECT_EQ(a.du_rms_V, b.du_rms_V);
  EXPECT_NE(a.du_rms_V, c.du_rms_V);
}

TEST(ClosedLoop, TraceBecomesALogWithReference) {
  const model::Gains g = Gains(20, 80, 30);
  model::ModelPlant plant(g.model, model::ModelPlantOptions{});
  model::TwistingLaw law(g);
  const model::Trajectory trajectory = model::PaperTrajectory();
  ClosedLoopSimulator simulator(trajectory);
  Trace trace;
  simulator.Run(&plant, &law, &trace);
  const model::RigLog log = ToLog(trace, 0.004, g.model);
  ASSERT_EQ(log.size(), 1141u);
  EXPECT_EQ(log.y_ref_m.size(), log.size());
  EXPECT_DOUBLE_EQ(log.y_ref_m.front(), -0.125);
  EXPECT_DOUBLE_EQ(log.t_s[1] - log.t_s[0], 0.004);
  EXPECT_EQ(*log.mass_kg, 32.0);
}

}  // namespace
}  // namespace pneumo::validate
