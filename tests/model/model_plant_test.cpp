// The plant of eq. 1-4 with sticking Coulomb friction: the integration error we accept, and
// friction that really sticks.
#include "pneumo/model/model_plant.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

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

// The spools' lag: the plant against an independent integration of the five-state system
// (p_P, p_N and the spool x, dx/dt = (u - x) / T, with a fine RK4 step), the carriage held by a
// friction it cannot break, under a ZOH input that reverses through null (psi+ and psi-).
TEST(ModelPlant, SpoolLagMatchesAFineIntegrationOfTheSpoolsOwnEquation) {
  Model m = test::PaperModel();
  m.mechanics.dry_friction_N = 1e6;
  const double lag = 2e-3, Ts = 0.004;
  ModelPlantOptions o = Ideal(1e-3);
  o.valve_lag_s = lag;
  ModelPlant lagged(m, o), unlagged(m, Ideal(1e-3));
  lagged.Reset(0.0);
  unlagged.Reset(0.0);
  const ActuatorParams<double> a = ParamsOf(m);
  State x = RestState(m, 0.0);
  double spool = 0.0;
  const auto rate = [&](const State& s, double spool_V) {
    State d = Derivative(a, spool_V, State{s.p_P_Pa, s.p_N_Pa, 0.0, s.y_m}, 0.0);
    d.v_m_s = d.y_m = 0.0;
    return d;
  };
  const auto axpy = [](const State& s, double h, const State& d) {
    return State{s.p_P_Pa + h * d.p_P_Pa, s.p_N_Pa + h * d.p_N_Pa, s.v_m_s, s.y_m};
  };
  double max_error = 0.0, max_lag_effect = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double u = k % 10 < 5 ? 3.0 : -2.0;  // 20 ms steps either way
    const int fine = 400;
    const double h = Ts / fine;
    for (int i = 0; i < fine; ++i) {  // RK4 of (p_P, p_N, x)
      const auto sr = [&](double xs) { return (u - xs) / lag; };
      const State k1 = rate(x, spool);
      const double s1 = sr(spool);
      const State k2 = rate(axpy(x, 0.5 * h, k1), spool + 0.5 * h * s1);
      const double s2 = sr(spool + 0.5 * h * s1);
      const State k3 = rate(axpy(x, 0.5 * h, k2), spool + 0.5 * h * s2);
      const double s3 = sr(spool + 0.5 * h * s2);
      const State k4 = rate(axpy(x, h, k3), spool + h * s3);
      const double s4 = sr(spool + h * s3);
      x.p_P_Pa += h / 6 * (k1.p_P_Pa + 2 * k2.p_P_Pa + 2 * k3.p_P_Pa + k4.p_P_Pa);
      x.p_N_Pa += h / 6 * (k1.p_N_Pa + 2 * k2.p_N_Pa + 2 * k3.p_N_Pa + k4.p_N_Pa);
      spool += h / 6 * (s1 + 2 * s2 + 2 * s3 + s4);
    }
    lagged.Advance(u, Ts);
    unlagged.Advance(u, Ts);
    const State p = lagged.true_state(), q = unlagged.true_state();
    EXPECT_EQ(p.y_m, 0.0);
    max_error = std::max({max_error, std::abs(p.p_P_Pa - x.p_P_Pa), std::abs(p.p_N_Pa - x.p_N_Pa)});
    max_lag_effect = std::max(max_lag_effect, std::abs(q.p_P_Pa - x.p_P_Pa));
  }
  // The pressure sensor's noise is ~1 kPa; the lag itself moves the pressures by far more.
  EXPECT_LT(max_error, 100.0);
  EXPECT_GT(max_lag_effect, 5000.0);
  std::printf("spool lag 2 ms: max pressure error %.3g Pa against a fine integration; the lag "
              "moves them by up to %.3g Pa\n", max_error, max_lag_effect);
}

TEST(ModelPlant, ValveLagIsTheOneTheModelsFlowsWereIdentifiedThrough) {
  Model m = test::PaperModel();
  EXPECT_EQ(ValveLag(m), 0.0);  // the model does not say
  m.fit = {{"valve_lag", {{"lag_s", 0.0018}, {"estimated", true}}}};
  EXPECT_EQ(ValveLag(m), 0.0018);
  for (const nlohmann::json& bad : {nlohmann::json(-1e-3), nlohmann::json(0.5), nlohmann::json("2 ms"),
                                   nlohmann::json(nullptr)}) {
    m.fit["valve_lag"]["lag_s"] = bad;
    try {
      ValveLag(m);
      ADD_FAILURE() << bad.dump() << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("fit.valve_lag.lag_s"), std::string::npos) << e.what();
    }
  }
}

// Stribeck friction: sliding at v the friction is F_c (1 + (r - 1) exp(-(v / v_s)^2)), r the
// breakaway ratio. At v = v_s the carriage decelerates by (r - 1) F_c / (e M) more than under
// the Coulomb level alone; far above v_s by nothing more.
TEST(ModelPlant, StribeckFrictionFallsFromTheBreakawayForceToTheCoulombLevel) {
  const Model m = test::PaperModel();
  const ActuatorParams<double> a = ParamsOf(m);
  const double Fc = 20.0, r = 1.5, vs = 0.02;
  const ModelPlant::System coulomb{&a, Fc, r * Fc, 1.0, m.geometry.stroke_m};
  ModelPlant::System stribeck = coulomb;
  stribeck.stribeck_velocity_m_s = vs;
  State x = RestState(m, 0.0);
  for (const double v : {vs, -vs, 10.0 * vs}) {
    x.v_m_s = v;
    const Motion motion = v > 0.0 ? Motion::kForward : Motion::kBackward;
    const double extra = (r - 1.0) * Fc * std::exp(-(v / vs) * (v / vs)) / m.mechanics.mass_kg;
    EXPECT_NEAR(coulomb.Rate(x, motion).v_m_s - stribeck.Rate(x, motion).v_m_s,
                (v > 0.0 ? 1.0 : -1.0) * extra, 1e-12 * (1.0 + extra))
        << "v " << v;
  }
}

TEST(ModelPlant, StribeckVelocityIsTheOneIdentifyFitted) {
  Model m = test::PaperModel();
  EXPECT_EQ(StribeckVelocity(m), 0.0);  // the model does not say: the Coulomb level throughout
  m.fit = {{"friction_rate", {{"stribeck_velocity_m_s", 0.0259}}}};
  EXPECT_EQ(StribeckVelocity(m), 0.0259);
  for (const nlohmann::json& bad : {nlohmann::json(0.0), nlohmann::json(-0.01), nlohmann::json(2.0),
                                    nlohmann::json("fast")}) {
    m.fit["friction_rate"]["stribeck_velocity_m_s"] = bad;
    try {
      StribeckVelocity(m);
      ADD_FAILURE() << bad.dump() << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("fit.friction_rate.stribeck_velocity_m_s"), std::string::npos)
          << e.what();
    }
  }
}

// What a model's identification measured reaches the plant that stands for it.
TEST(ModelPlant, PlantOptionsOfAModelCarryItsStictionAndSpoolLag) {
  Model m = test::PaperModel();
  const ModelPlantOptions bare = PlantOptionsOf(m, 0.002);
  EXPECT_EQ(bare.sample_time_s, 0.002);
  EXPECT_EQ(bare.sensors.position_span_m, m.geometry.stroke_m);
  EXPECT_EQ(bare.breakaway_ratio, 1.0);  // the model does not say: sticks at the Coulomb level
  EXPECT_EQ(bare.valve_lag_s, 0.0);
  m.mechanics.dry_friction_N = 20.0;
  m.fit = {{"breakaway_friction_N", 30.0},
           {"valve_lag", {{"lag_s", 0.0018}}},
           {"friction_rate", {{"stribeck_velocity_m_s", 0.0259}}}};
  const ModelPlantOptions o = PlantOptionsOf(m, 0.004);
  EXPECT_DOUBLE_EQ(o.breakaway_ratio, 1.5);
  EXPECT_EQ(o.valve_lag_s, 0.0018);
  EXPECT_EQ(o.stribeck_velocity_m_s, 0.0);  // off: not yet the default (README)
}

}  // namespace
}  // namespace pneumo::model
