// Metrics against values computed by hand on short synthetic runs.
#include "pneumo/validate/metrics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace pneumo::validate {
namespace {

using model::Segment;

TEST(Metrics, HandComputedValuesOnASyntheticRun) {
  // Hold 1 s, move 1 s, hold 1 s; samples every 0.25 s: t = 0, 0.25, ..., 2.75 (12 samples).
  const model::Trajectory traj(0.0, {{Segment::Kind::kHold, 1.0, 0.0},
                                     {Segment::Kind::kMove, 1.0, 0.1},
                                     {Segment::Kind::kHold, 1.0, 0.0}});
  MetricsAccumulator acc(traj, /*steady_window_s=*/0.5);
  const double errors[12] = {0.001, 0.001, 0.002, 0.004, 0.010, -0.020, 0.005, 0.001,
                             0.003, -0.001, 0.002, 0.002};
  const double u[12] = {0, 1, 1, -1, 2, 2, 2, 0, 0, 0, 0, 0};
  for (int k = 0; k < 12; ++k) acc.Add(0.25 * k, errors[k], 0.0, u[k], k == 5);
  const Metrics m = acc.Finish(0.25);
  EXPECT_EQ(m.samples, 12u);
  EXPECT_DOUBLE_EQ(m.max_error_m, 0.020);
  EXPECT_DOUBLE_EQ(m.max_error_moves_m, 0.020);  // samples 4..7 lie in the move [1, 2)
  // Hold windows: [0.5, 1) -> samples 2, 3: mean 0.003; [2.5, 3) -> samples 10, 11: mean 0.002.
  EXPECT_DOUBLE_EQ(m.steady_state_error_m, 0.003);
  double sq = 0;
  for (double e : errors) sq += e * e;
  EXPECT_DOUBLE_EQ(m.rms_error_m, std::sqrt(sq / 12));
  // du = 1, 0, -2, 3, 0, 0, -2, 0, 0, 0, 0: sum of squares 18, TV 8 over 11 intervals of 0.25 s.
  EXPECT_DOUBLE_EQ(m.du_rms_V, std::sqrt(18.0 / 11));
  EXPECT_DOUBLE_EQ(m.u_total_variation_V_per_s, 8.0 / (11 * 0.25));
  EXPECT_DOUBLE_EQ(m.saturated_fraction, 1.0 / 12);
}

TEST(Metrics, ResetForgetsThePreviousRun) {
  const model::Trajectory traj(0.0, {{Segment::Kind::kHold, 1.0, 0.0}});
  MetricsAccumulator acc(traj);
  acc.Add(0.0, 0.5, 0.0, 3.0, true);
  acc.Reset();
  acc.Add(0.0, 0.001, 0.0, 0.0, false);
  const Metrics m = acc.Finish(0.004);
  EXPECT_DOUBLE_EQ(m.max_error_m, 0.001);
  EXPECT_EQ(m.samples, 1u);
  EXPECT_EQ(m.saturated_fraction, 0.0);
}

// The vibration metric is a 2nd-order Butterworth high-pass (bilinear, prewarped at f_c): on a
// sine of frequency f its steady-state gain is 1 / sqrt(1 + (tan(pi f_c Ts) / tan(pi f Ts))^4),
// so the RMS of a long run is that gain times amplitude / sqrt(2).
double VibrationOfASine(double amplitude, double f_Hz, double Ts) {
  const model::Trajectory traj(0.0, {{Segment::Kind::kHold, 40.0, 0.0}});
  MetricsAccumulator acc(traj, MetricsOptions{.vibration_highpass_Hz = 10.0});
  acc.Reset(Ts);
  const auto n = static_cast<int>(40.0 / Ts);
  for (int k = 0; k < n; ++k)
    acc.Add(k * Ts, 0.0, 0.0, 0.0, false, 0.0, amplitude * std::sin(2 * M_PI * f_Hz * k * Ts));
  return acc.Finish(Ts).vibration_rms_m_s;
}

double ButterworthGain(double f_Hz, double Ts) {
  const double r = std::tan(M_PI * 10.0 * Ts) / std::tan(M_PI * f_Hz * Ts);
  return 1.0 / std::sqrt(1.0 + r * r * r * r);
}

TEST(Metrics, VibrationIsTheVelocityErrorAboveTenHertz) {
  const double Ts = 0.004;
  // 40 Hz passes (gain 0.996), 1 Hz, the trajectory's band, is cut by ~100^2.
  EXPECT_NEAR(VibrationOfASine(0.01, 40.0, Ts), ButterworthGain(40.0, Ts) * 0.01 / std::sqrt(2.0),
              2e-5);
  EXPECT_NEAR(VibrationOfASine(0.01, 10.0, Ts), 0.01 / std::sqrt(2.0) / std::sqrt(2.0), 2e-5);
  const double slow = VibrationOfASine(0.1, 1.0, Ts);
  EXPECT_NEAR(slow, ButterworthGain(1.0, Ts) * 0.1 / std::sqrt(2.0), 2e-5);
  EXPECT_LT(slow, 1e-3);
}

}  // namespace
}  // namespace pneumo::validate
