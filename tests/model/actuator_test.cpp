// Eq. 1-4 against hand-derived partial derivatives (by finite differences of the code), and
// invariants of the physics that any correct implementation must keep.
#include "pneumo/model/actuator.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "support/paper_model.hpp"

namespace pneumo::model {
namespace {

constexpr double kKrT = 1.2 * 287.0 * 293.0;

// Central difference of a component of Derivative() with respect to one input.
template <class F>
double CentralDifference(F f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

TEST(Actuator, PressureRateMatchesHandDerivedPartials) {
  const Model m = test::PaperModel();
  const auto a = ParamsOf(m);
  const State x{4.0e5, 5.0e5, 0.3, 0.05};
  const double u = 2.0;
  const double V_P = 1.0e-5 + 8.0425e-4 * (0.25 + 0.05);
  // d(dp_P/dt)/dv = -k S_P p_P / V_P (eq. 1: the volume-change term), exact since linear in v.
  const double dv = CentralDifference(
      [&](double v) { return Derivative(a, u, State{x.p_P_Pa, x.p_N_Pa, v, x.y_m}, 0.0).p_P_Pa; },
      x.v_m_s, 1e-3);
  EXPECT_NEAR(dv, -1.2 * 8.0425e-4 * 4.0e5 / V_P, 1e-9 * std::abs(dv));
  // d(dp_P/dt)/du = k r T psi_pos(p_P) / V_P for u > 0 (eq. 2 is affine in u on each side).
  const double psi = EvaluatePolynomial<double>(m.flow.P.psi_pos_kg_per_s_V, 4.0e5);
  const double du = CentralDifference(
      [&](double w) { return Derivative(a, w, x, 0.0).p_P_Pa; }, u, 1e-3);
  EXPECT_NEAR(du, kKrT * psi / V_P, 1e-9 * std::abs(du));
  // d(dv/dt)/dp_P = S_P / M and d(dv/dt)/dp_N = -S_N / M (k7, k8 of eq. 3).
  const double dpP = CentralDifference(
      [&](double p) { return Derivative(a, u, State{p, x.p_N_Pa, x.v_m_s, x.y_m}, 0.0).v_m_s; },
      x.p_P_Pa, 10.0);
  EXPECT_NEAR(dpP, 8.0425e-4 / 32.0, 1e-12);
  const double dpN = CentralDifference(
      [&](double p) { return Derivative(a, u, State{x.p_P_Pa, p, x.v_m_s, x.y_m}, 0.0).v_m_s; },
      x.p_N_Pa, 10.0);
  EXPECT_NEAR(dpN, -4.9009e-4 / 32.0, 1e-12);
}

TEST(Actuator, PressureRateSatisfiesMassBalanceWithVolumeDerivative) {
  // V dp/dt + k p dV/dt = k r T q_m, with dV/dt by finite differences of the volume along y.
  const Model m = test::PaperModel();
  const auto a = ParamsOf(m);
  const State x{3.0e5, 5.5e5, -0.4, -0.1};
  const double u = -3.0;
  const State d = Derivative(a, u, x, 0.0);
  const double h = 1e-6;
  const double dVP = (VolumeP(a, x.y_m + x.v_m_s * h) - VolumeP(a, x.y_m - x.v_m_s * h)) / (2 * h);
  const double dVN = (VolumeN(a, x.y_m + x.v_m_s * h) - VolumeN(a, x.y_m - x.v_m_s * h)) / (2 * h);
  const double qP = MassFlow(a.flow_P, u, x.p_P_Pa);
  const double qN = MassFlow(a.flow_N, -u, x.p_N_Pa);
  EXPECT_NEAR(VolumeP(a, x.y_m) * d.p_P_Pa + 1.2 * x.p_P_Pa * dVP, kKrT * qP, 1e-8 * kKrT * std::abs(qP));
  EXPECT_NEAR(VolumeN(a, x.y_m) * d.p_N_Pa + 1.2 * x.p_N_Pa * dVN, kKrT * qN, 1e-8 * kKrT * std::abs(qN));
}

TEST(Actuator, MechanicsIsNewtonsLawWithFormatsSignConventions) {
  const Model m = test::PaperModel();
  const auto a = ParamsOf(m);
  const State x{4.0e5, 5.0e5, 0.2, 0.0};
  const double friction = 15.0;
  const double expected =
      (8.0425e-4 * 4.0e5 - 4.9009e-4 * 5.0e5 - 50.0 * 0.2 - friction - 31.4) / 32.0;
  EXPECT_NEAR(Derivative(a, 0.0, x, friction).v_m_s, expected, 1e-12);
  EXPECT_EQ(Derivative(a, 0.0, x, friction).y_m, 0.2);
}

TEST(Actuator, NoFlowAndNoMotionKeepsPressuresConstant) {
  Model m = test::PaperModel();
  for (ChamberFlow* c : {&m.flow.P, &m.flow.N}) c->phi_kg_per_s = {0.0};
  const auto a = ParamsOf(m);
  const State d = Derivative(a, 0.0, State{2.5e5, 6.0e5, 0.0, 0.1}, 0.0);
  EXPECT_EQ(d.p_P_Pa, 0.0);
  EXPECT_EQ(d.p_N_Pa, 0.0);
}

TEST(Actuator, ClosedChambersKeepPolytropicInvariantAlongAMotion) {
  // With q_m = 0, eq. 1 gives d(p V^k)/dt = 0: integrate a forced motion y(t) and check p V^k.
  Model m = test::PaperModel();
  for (ChamberFlow* c : {&m.flow.P, &m.flow.N}) c->phi_kg_per_s = {0.0};
  const auto a = ParamsOf(m);
  State x{3.0e5, 4.0e5, 0.5, -0.1};
  const double h = 1e-5;
  const double invariant_P = x.p_P_Pa * std::pow(VolumeP(a, x.y_m), 1.2);
  const double invariant_N = x.p_N_Pa * std::pow(VolumeN(a, x.y_m), 1.2);
  for (int i = 0; i < 40000; ++i) {  // 0.4 s of y = -0.1 + 0.1 sin(5 t) (prescribed motion)
    auto rate = [&](const State& s, double t) {
      State d = Derivative(a, 0.0, s, 0.0);
      d.v_m_s = -2.5 * std::sin(5.0 * t);  // v = 0.5 cos(5 t)
      return d;
    };
    const double t = i * h;
    const State k1 = rate(x, t), k2 = rate(x + (h / 2) * k1, t + h / 2),
                k3 = rate(x + (h / 2) * k2, t + h / 2), k4 = rate(x + h * k3, t + h);
    x = x + (h / 6) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  EXPECT_GT(std::abs(x.y_m + 0.1), 0.05);  // it really moved
  EXPECT_NEAR(x.p_P_Pa * std::pow(VolumeP(a, x.y_m), 1.2), invariant_P, 1e-9 * invariant_P);
  EXPECT_NEAR(x.p_N_Pa * std::pow(VolumeN(a, x.y_m), 1.2), invariant_N, 1e-9 * invariant_N);
}

TEST(Actuator, PositiveInputRaisesPPAndLowersPN) {
  const Model m = test::PaperModel();
  const auto a = ParamsOf(m);
  const State x{4.0e5, 4.0e5, 0.0, 0.0};
  const State d0 = Derivative(a, 0.0, x, 0.0);
  const State d = Derivative(a, 5.0, x, 0.0);
  EXPECT_GT(d.p_P_Pa, d0.p_P_Pa);
  EXPECT_LT(d.p_N_Pa, d0.p_N_Pa);
  EXPECT_GT(d.p_P_Pa, 0.0);
  EXPECT_LT(d.p_N_Pa, 0.0);
}

TEST(Actuator, PolynomialIsAscendingInBar) {
  const std::vector<double> c{1.0, 2.0, 3.0};  // 1 + 2 x + 3 x^2, x = p / 1e5
  EXPECT_DOUBLE_EQ(EvaluatePolynomial<double>(c, 2.0e5), 1.0 + 4.0 + 12.0);
  EXPECT_EQ(EvaluatePolynomial<double>(std::vector<double>{}, 3.0e5), 0.0);
}

TEST(Actuator, PaperCoefficientsFollowEquation3) {
  const Model m = test::PaperModel();
  const auto a = ParamsOf(m);
  const State x{3.0e5, 5.0e5, 0.1, 0.0};
  const auto c = CoefficientsOf(a, x, -1);
  EXPECT_DOUBLE_EQ(c.k[2], kKrT * EvaluatePolynomial<double>(m.flow.P.psi_neg_kg_per_s_V, 3.0e5));
  EXPECT_DOUBLE_EQ(c.k[5], -kKrT * EvaluatePolynomial<double>(m.flow.N.psi_pos_kg_per_s_V, 5.0e5));
  EXPECT_DOUBLE_EQ(c.k[3], -1.2 * 8.0425e-4);
  EXPECT_DOUBLE_EQ(c.k[6], 1.2 * 4.9009e-4);
  EXPECT_DOUBLE_EQ(c.k[9], -50.0 / 32.0);
  // Eq. 4 with these k reproduces eq. 1.
  const double u = -2.0;
  const State d = Derivative(a, u, x, 0.0);
  EXPECT_NEAR(d.p_P_Pa, (c.k[1] + c.k[2] * u + c.k[3] * x.p_P_Pa * x.v_m_s) / VolumeP(a, x.y_m),
              1e-9 * std::abs(d.p_P_Pa));
  EXPECT_NEAR(d.p_N_Pa, (c.k[4] + c.k[5] * u + c.k[6] * x.p_N_Pa * x.v_m_s) / VolumeN(a, x.y_m),
              1e-9 * std::abs(d.p_N_Pa));
}

}  // namespace
}  // namespace pneumo::model
