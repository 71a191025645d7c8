// The law of formats.md's Gains section: A0, B0 of eq. 14 checked against an independent
// computation (the second difference of s along a simulated trajectory), and the twisting switch.
#include "pneumo/model/law.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "pneumo/model/model_plant.hpp"
#include "support/paper_model.hpp"

namespace pneumo::model {
namespace {

Gains TestGains(const Model& m) {
  Gains g;
  g.controller = {"twisting", 20.0, 80.0, 20.0, 0.004, 10.0};
  g.model = m;
  return g;
}

TEST(Law, A0AndB0MatchSecondDifferenceOfSAlongTheNominalModel) {
  // Nominal model without dry friction is exactly s'' = A0 + B0 u (F = -F_ext / M, dF/dt = 0).
  Model m = test::PaperModel();
  m.mechanics.dry_friction_N = 0.0;
  const auto a = ParamsOf(m);
  const Trajectory ref = PaperTrajectory();
  const double lambda = 15.0;
  ModelPlantOptions options;
  options.max_step_s = 1e-5;
  options.sensors.ideal = true;
  ModelPlant plant(m, options);
  for (double u : {2.0, -1.5}) {
    plant.Reset(-0.125);
    plant.set_state(State{3.2e5, 4.6e5, 0.05, -0.12}, Motion::kForward);
    const double h = 2e-4;
    const double t0 = 0.6;  // the reference is moving: its dddy and ddy enter A0
    // March the plant to t0 - h, then sample s at t0 - h, t0, t0 + h with u held constant.
    plant.Advance(u, t0 - h);
    double s[3];
    State mid{};
    for (int i = 0; i < 3; ++i) {
      const State x = plant.true_state();
      if (i == 1) mid = x;
      const Measurement meas{0, x.p_P_Pa, x.p_N_Pa, x.y_m, x.v_m_s, 0};
      s[i] = SlidingVariable(meas, ref.At(t0 - h + i * h), lambda);
      if (i < 2) plant.Advance(u, h);
    }
    const double second_difference = (s[2] - 2 * s[1] + s[0]) / (h * h);
    const DriftAndGain dg = NominalDriftAndGain(a, mid, ref.At(t0), lambda, u > 0 ? 1 : -1);
    EXPECT_NEAR(dg.A0 + dg.B0 * u, second_difference, 1e-3 * std::abs(dg.B0 * u) + 1e-2)
        << "u = " << u;
  }
}

TEST(Law, B0IsPositiveOverTheOperatingDomain) {
  const Model m = test::PaperModel();
  const auto a = ParamsOf(m);
  for (double pP = 1.5e5; pP <= 6.5e5; pP += 0.25e5)
    for (double pN = 1.5e5; pN <= 6.5e5; pN += 0.25e5)
      for (double y = -0.2; y <= 0.2; y += 0.05)
        for (int sign : {-1, 1})
          EXPECT_GT(NominalDriftAndGain(a, State{pP, pN, 0.0, y}, {}, 15.0, sign).B0, 0.0)
              << pP << " " << pN << " " << y << " " << sign;
}

TEST(Law, TwistingPicksAlphaMWhenMovingAwayFromTheSurface) {
  const Model m = test::PaperModel();
  TwistingLaw law(TestGains(m));
  const ReferencePoint ref{0.0, 0.0, 0.0, 0.0};
  Measurement meas{0, 4e5, 5e5, 0.001, 0.0, 0};  // s = lambda * 0.001 = 0.02 > 0
  LawOutput first = law.Step(meas, ref);
  EXPECT_DOUBLE_EQ(first.v_c, -20.0);  // no previous sample: ds = 0, alpha_m
  meas.y_m = 0.002;                    // s grows: s ds > 0 -> alpha_M
  LawOutput second = law.Step(meas, ref);
  EXPECT_DOUBLE_EQ(second.v_c, -80.0);
  meas.y_m = 0.0015;  // s shrinks: alpha_m
  EXPECT_DOUBLE_EQ(law.Step(meas, ref).v_c, -20.0);
  meas.y_m = -0.001;  // s < 0, shrinking further away: s ds > 0 -> +alpha_M
  EXPECT_DOUBLE_EQ(law.Step(meas, ref).v_c, 80.0);
}

TEST(Law, InvertsTheNominalModelAndSaturates) {
  const Model m = test::PaperModel();
  TwistingLaw law(TestGains(m));
  const ReferencePoint ref{0.0, 0.0, 0.0, 0.0};
  const Measurement meas{0, 4e5, 5e5, 0.001, 0.0, 0};
  const LawOutput out = law.Step(meas, ref);
  const DriftAndGain dg = NominalDriftAndGain(ParamsOf(m), State{4e5, 5e5, 0.0, 0.001}, ref, 20.0,
                                              out.u_V >= 0 ? 1 : -1);
  EXPECT_NEAR(out.u_V, (-20.0 - dg.A0) / dg.B0, 1e-12);
  EXPECT_NEAR(dg.A0 + dg.B0 * out.u_V, out.v_c, 1e-9);  // eq. 15 gives s'' = v_c on the model
  EXPECT_FALSE(out.saturated);
  // A huge error asks for more than 10 V.
  TwistingLaw law2(TestGains(m));
  const LawOutput sat = law2.Step(Measurement{0, 4e5, 5e5, 0.0, 5.0, 0}, ref);
  EXPECT_TRUE(sat.saturated);
  EXPECT_DOUBLE_EQ(std::abs(sat.u_V), 10.0);
}

TEST(Law, RejectsGainsThatAreNotATwistingLaw) {
  Gains g = TestGains(test::PaperModel());
  g.controller.alpha_M = g.controller.alpha_m;
  EXPECT_THROW(TwistingLaw{g}, std::invalid_argument);
  g = TestGains(test::PaperModel());
  g.controller.law = "super-twisting";
  EXPECT_THROW(TwistingLaw{g}, std::invalid_argument);
}

TEST(Law, NonFiniteSensorsGiveNullCommand) {
  TwistingLaw law(TestGains(test::PaperModel()));
  const LawOutput out = law.Step(Measurement{0, NAN, 5e5, 0.0, 0.0, 0}, ReferencePoint{});
  EXPECT_EQ(out.u_V, 0.0);
}

}  // namespace
}  // namespace pneumo::model
