// The plant of eq. 1-4 with sticking Coulomb friction: the integration error we accept, and
// friction that really sticks.
#include "pneumo/model/model_plant.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "support/paper_model.hpp"

namespace pneumo::model {
namespace {

ModelPlantOptions Ideal(double max_step_s) {
  ModelPlantOptions o;
  o.max_step_s = max_step_s;
  o.sensors.ideal = true;
  return o;
}

// An open-loop input rich enough to move, reverse and stick: ZOH at 4 ms.
double Input(int k) { return 2.5 * std::sin(0.02 * k) + 1.5 * std::sin(0.11 * k); }

// Accepted integration error of the default 1 ms RK4 step against a 1/16 ms step over 4 s of
// stick-slip motion: 2 um in position (2 % of the paper's 86 um steady-state error), 2 mm/s in
// velocity and 500 Pa in pressure (half the pressure sensor's noise).
TEST(ModelPlant, DefaultStepIsWithinTheStatedErrorOfAFineStep) {
  const Model m = test::PaperModel();
  ModelPlant coarse(m, Ideal(1e-3)), fine(m, Ideal(1e-3 / 16));
  coarse.Reset(0.0);
  fine.Reset(0.0);
  double max_dy = 0, max_dv = 0, max_dp = 0, travel = 0;
  int reversals = 0;
  double previous_v = 0;
  for (int k = 0; k < 1000; ++k) {
    coarse.Advance(Input(k), 0.004);
    fine.Advance(Input(k), 0.004);
    const State a = coarse.true_state(), b = fine.true_state();
    max_dy = std::max(max_dy, std::abs(a.y_m - b.y_m));
    max_dv = std::max(max_dv, std::abs(a.v_m_s - b.v_m_s));
    max_dp = std::max({max_dp, std::abs(a.p_P_Pa - b.p_P_Pa), std::abs(a.p_N_Pa - b.p_N_Pa)});
    travel = std::max(travel, std::abs(b.y_m));
    if (b.v_m_s * previous_v < 0) ++reversals;
    if (b.v_m_s != 0) previous_v = b.v_m_s;
  }
  EXPECT_GT(travel, 0.02);   // the carriage really moved
  EXPECT_GE(reversals, 2);   // and reversed through the friction discontinuity
  EXPECT_LT(max_dy, 2e-6);
  EXPECT_LT(max_dv, 2e-3);
  EXPECT_LT(max_dp, 500.0);
}

TEST(ModelPlant, DryFrictionHoldsTheCarriageBelowBreakaway) {
  Model m = test::PaperModel();
  m.mechanics.dry_friction_N = 40.0;
  for (ChamberFlow* c : {&m.flow.P, &m.flow.N}) {
    c->phi_kg_per_s = {0.0};  // closed valves: pressures only change through motion
  }
  ModelPlant plant(m, Ideal(1e-3));
  // Drive force S_P p_P - S_N p_N - F_ext = 30 N < 40 N: it must not move at all.
  const double pN = 5.0e5, pP = (30.0 + 31.4 + 4.9009e-4 * pN) / 8.0425e-4;
  plant.set_state(State{pP, pN, 0.0, 0.01}, Motion::kStuck);
  plant.Advance(0.0, 2.0);
  EXPECT_EQ(plant.true_state().y_m, 0.01);
  EXPECT_EQ(plant.true_state().v_m_s, 0.0);
  // 50 N > 40 N: it slides, towards +y.
  const double pP2 = (50.0 + 31.4 + 4.9009e-4 * pN) / 8.0425e-4;
  plant.set_state(State{pP2, pN, 0.0, 0.01}, Motion::kStuck);
  plant.Advance(0.0, 0.01);
  EXPECT_GT(plant.true_state().y_m, 0.01);
  EXPECT_EQ(plant.motion(), Motion::kForward);
}

// Breakaway barely reached while the valve empties P: the carriage starts to slide from rest and
// stops again within the step. The step must still advance (it once was cut to zero length over
// and over, freezing the pressures for the whole sample).
TEST(ModelPlant, BreakawayThatStopsWithinTheStepStillAdvancesThePressures) {
  const Model m = test::PaperModel();
  ModelPlant plant(m, Ideal(1e-3));
  const double pN = 5.0e5, pP = (20.0 + 1e-3 + 31.4 + 4.9009e-4 * pN) / 8.0425e-4;
  plant.set_state(State{pP, pN, 0.0, 0.01}, Motion::kStuck);
  plant.Advance(-10.0, 0.004);
  EXPECT_LT(plant.true_state().p_P_Pa, pP - 1000.0);
  EXPECT_GT(plant.true_state().p_N_Pa, pN + 1000.0);
  EXPECT_NEAR(plant.true_state().y_m, 0.01, 1e-6);
  EXPECT_EQ(plant.motion(), Motion::kStuck);
}

TEST(ModelPlant, SlidingCarriageComesToRestAndSticks) {
  Model m = test::PaperModel();
  for (ChamberFlow* c : {&m.flow.P, &m.flow.N}) c->phi_kg_per_s = {0.0};
  ModelPlant plant(m, Ideal(1e-3));
  State x = RestState(m, 0.0);
  x.v_m_s = 0.2;  // launched; the pneumatic spring and friction stop it
  plant.set_state(x, Motion::kForward);
  plant.Advance(0.0, 3.0);
  EXPECT_EQ(plant.motion(), Motion::kStuck);
  EXPECT_EQ(plant.true_state().v_m_s, 0.0);
  const double y = plant.true_state().y_m;
  plant.Advance(0.0, 1.0);
  EXPECT_EQ(plant.true_state().y_m, y);
}

TEST(ModelPlant, RestStateBalancesTheForces) {
  const Model m = test::PaperModel();
  const State x = RestState(m, 0.05);
  EXPECT_NEAR(8.0425e-4 * x.p_P_Pa - 4.9009e-4 * x.p_N_Pa, 31.4, 1e-9);
  EXPECT_NEAR(0.5 * (x.p_P_Pa + x.p_N_Pa), 4.0e5, 1e-6);
  EXPECT_EQ(x.y_m, 0.05);
}

TEST(ModelPlant, EndStopStopsTheCarriage) {
  const Model m = test::PaperModel();
  ModelPlant plant(m, Ideal(1e-3));
  plant.Reset(0.2);
  for (int k = 0; k < 500; ++k) plant.Advance(10.0, 0.004);
  EXPECT_EQ(plant.true_state().y_m, 0.25);
  EXPECT_EQ(plant.true_state().v_m_s, 0.0);
  EXPECT_NE(plant.Measure().status & kStatusEndStop, 0u);
}

TEST(ModelPlant, NoisySensorsAreDeterministicForASeed) {
  const Model m = test::PaperModel();
  ModelPlantOptions o;
  o.seed = 7;
  ModelPlant a(m, o), b(m, o);
  o.seed = 8;
  ModelPlant c(m, o);
  for (auto* p : {&a, &b, &c}) p->Reset(0.0);
  const Measurement ma = a.Measure(), mb = b.Measure(), mc = c.Measure();
  EXPECT_EQ(ma.p_P_Pa, mb.p_P_Pa);
  EXPECT_EQ(ma.y_m, mb.y_m);
  EXPECT_NE(ma.p_P_Pa, mc.p_P_Pa);
  // 16 bits over 1 MPa: a pressure reading is a multiple of the LSB.
  const double lsb = 1.0e6 / 65535.0;
  EXPECT_NEAR(std::remainder(ma.p_P_Pa, lsb), 0.0, 1e-6);
}

}  // namespace
}  // namespace pneumo::model
