// The virtual rig's physics: sticking, breakaway, end stops, signs, spool lag, determinism.
#include "pneumo/rig/virtual_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pneumo/model/measurement.hpp"

namespace pneumo::rig {
namespace {

constexpr double kS_P = 8.0425e-4;
constexpr double kS_N = 4.9009e-4;
constexpr double kF_ext = 1.0e5 * (kS_P - kS_N);  // 31.416 N

RigParams ClosedValveParams() {
  RigParams p = DefaultRigParams();
  p.valve_P.leakage_fraction = 0.0;
  p.valve_N.leakage_fraction = 0.0;
  return p;
}

// A stuck carriage at y = 0 whose pressures give drive force `drive_N`, p_N = 5 bar.
RigState StateWithDrive(double drive_N) {
  RigState x;
  x.p_N_Pa = 5.0e5;
  x.p_P_Pa = (kF_ext + drive_N + kS_N * x.p_N_Pa) / kS_P;
  return x;
}

VirtualRigOptions Ideal() { return {.max_step_s = 2.5e-4, .seed = 1, .ideal_sensors = true}; }

TEST(VirtualRig, ResetBalancesThePressuresAtRest) {
  VirtualRig rig(DefaultRigParams(), Ideal());
  rig.Reset(0.1);
  const RigState& x = rig.full_state();
  // S_P p_P - S_N p_N = F_ext with p_P + p_N = 8 bar:
  // p_N = (2 S_P 4e5 - F_ext) / (S_P + S_N) = 472,815.5 Pa, p_P = 327,184.5 Pa.
  EXPECT_NEAR(x.p_N_Pa, (2.0 * kS_P * 4.0e5 - kF_ext) / (kS_P + kS_N), 1e-6);
  EXPECT_NEAR(x.p_N_Pa, 472815.5, 0.1);
  EXPECT_NEAR(x.p_P_Pa + x.p_N_Pa, 8.0e5, 1e-6);
  EXPECT_NEAR(kS_P * x.p_P_Pa - kS_N * x.p_N_Pa, kF_ext, 1e-9);
  EXPECT_EQ(x.y_m, 0.1);
  EXPECT_EQ(x.v_m_s, 0.0);
  EXPECT_EQ(x.spool_P_V, 0.0);
  EXPECT_EQ(x.spool_N_V, 0.0);
  EXPECT_EQ(rig.motion(), model::Motion::kStuck);
  EXPECT_EQ(rig.time_s(), 0.0);
}

TEST(VirtualRig, ClosedStuckCylinderKeepsPositionExactlyBelowBreakaway) {
  VirtualRig rig(ClosedValveParams(), Ideal());
  const RigState start = StateWithDrive(25.0);  // < F_s = 30 N
  rig.set_full_state(start, model::Motion::kStuck);
  for (int k = 0; k < 250; ++k) rig.Advance(/*u_V=*/0.0, 0.004);
  EXPECT_EQ(rig.full_state().y_m, 0.0);
  EXPECT_EQ(rig.full_state().v_m_s, 0.0);
  EXPECT_EQ(rig.full_state().p_P_Pa, start.p_P_Pa);
  EXPECT_EQ(rig.full_state().p_N_Pa, start.p_N_Pa);
  EXPECT_EQ(rig.motion(), model::Motion::kStuck);
}

TEST(VirtualRig, ClosedCylinderSlidesAboveBreakawayWithTheExpectedAcceleration) {
  VirtualRig rig(ClosedValveParams(), Ideal());
  rig.set_full_state(StateWithDrive(35.0), model::Motion::kStuck);
  rig.Advance(0.0, 1.0e-3);
  // a = (35 - F_s) / M = 5 / 27 m/s^2 at breakaway; over 1 ms the Stribeck drop
  // (10 N * (v/vs)^2 ~ 1e-3 N), the viscous force (~0.01 N) and the pressure change are tiny.
  const double a = 5.0 / 27.0;
  EXPECT_NEAR(rig.full_state().v_m_s, a * 1.0e-3, 0.01 * a * 1.0e-3);
  EXPECT_NEAR(rig.full_state().y_m, 0.5 * a * 1.0e-6, 0.01 * 0.5 * a * 1.0e-6);
  EXPECT_EQ(rig.motion(), model::Motion::kForward);

  rig.set_full_state(StateWithDrive(-35.0), model::Motion::kStuck);
  rig.Advance(0.0, 1.0e-3);
  EXPECT_NEAR(rig.full_state().v_m_s, -a * 1.0e-3, 0.01 * a * 1.0e-3);
  EXPECT_EQ(rig.motion(), model::Motion::kBackward);
}

TEST(VirtualRig, FullPositiveCommandEndsAtTheUpperEndStop) {
  VirtualRig rig(DefaultRigParams(), Ideal());
  rig.Reset(0.0);
  for (int k = 0; k < 500; ++k) rig.Advance(/*u_V=*/10.0, 0.004);
  EXPECT_EQ(rig.true_state().y_m, 0.25);
  EXPECT_EQ(rig.true_state().v_m_s, 0.0);
  const model::Measurement m = rig.Measure();
  EXPECT_NE(m.status & model::kStatusEndStop, 0u);
  EXPECT_EQ(m.y_m, 0.25);

  // Full negative command leaves the stop (once chamber P, 4.1e-4 m^3 at 7 bar, has blown down
  // below ~4.3 bar: time constant V / (k r T C rho0) ~ 0.34 s, so ~0.17 s) and ends at the lower.
  rig.Advance(-10.0, 0.1);
  EXPECT_EQ(rig.true_state().y_m, 0.25);
  rig.Advance(-10.0, 0.4);
  EXPECT_LT(rig.true_state().y_m, 0.25);
  EXPECT_EQ(rig.Measure().status & model::kStatusEndStop, 0u);
  for (int k = 0; k < 500; ++k) rig.Advance(-10.0, 0.004);
  EXPECT_EQ(rig.true_state().y_m, -0.25);
  EXPECT_NE(rig.Measure().status & model::kStatusEndStop, 0u);
}

TEST(VirtualRig, PositiveCommandRaisesPAndLowersN) {
  for (const double u : {2.0, 10.0}) {
    VirtualRig rig(DefaultRigParams(), Ideal());
    rig.Reset(0.0);
    const model::State before = rig.true_state();
    rig.Advance(u, 0.02);
    EXPECT_GT(rig.true_state().p_P_Pa, before.p_P_Pa) << u;
    EXPECT_LT(rig.true_state().p_N_Pa, before.p_N_Pa) << u;

    rig.Reset(0.0);
    rig.Advance(-u, 0.02);
    EXPECT_LT(rig.true_state().p_P_Pa, before.p_P_Pa) << u;
    EXPECT_GT(rig.true_state().p_N_Pa, before.p_N_Pa) << u;
  }
}

TEST(VirtualRig, LeakageAtNullPullsAChamberAtSupplyPressureDown) {
  RigParams p = DefaultRigParams();
  p.friction.coulomb_N = p.friction.static_N = 1.0e4;  // hold the carriage: pressure only
  VirtualRig rig(p, Ideal());
  RigState x = RigRestState(p, 0.0);
  x.p_P_Pa = p.supply_pressure_Pa;
  rig.set_full_state(x, model::Motion::kStuck);
  // dp_P/dt = k r T / V_P * q, q = -C_leak rho0 p_s (choked exhaust edge) = -1.24425e-4 kg/s,
  // V_P(0) = 1e-5 + 8.0425e-4 * 0.25 = 2.1106e-4 m^3, k r T = 1.2 * 287 * 293.15 = 100961 m^2/s^2.
  const RigSystem sys{&rig.params(), 0.0};
  EXPECT_NEAR(sys.Rate(x, model::Motion::kStuck).p_P_Pa, -100961.0 * 1.24425e-4 / 2.110625e-4, 0.5);
  rig.Advance(0.0, 0.004);
  EXPECT_LT(rig.true_state().p_P_Pa, p.supply_pressure_Pa);
  EXPECT_EQ(rig.true_state().y_m, 0.0);
}

TEST(VirtualRig, SpoolFollowsAFirstOrderLag) {
  VirtualRig rig(DefaultRigParams(), Ideal());
  rig.Reset(0.0);
  const double tau = 0.002;
  double t = 0.0;
  for (int k = 1; k <= 20; ++k) {
    rig.Advance(/*u_V=*/4.0, 5.0e-4);
    t += 5.0e-4;
    const double expected = 4.0 * (1.0 - std::exp(-t / tau));
    // RK4 with h = tau / 8: local error ~ (h/tau)^5 / 120 = 2.5e-7 relative per step.
    EXPECT_NEAR(rig.full_state().spool_P_V, expected, 1e-4) << t;
    EXPECT_NEAR(rig.full_state().spool_N_V, -expected, 1e-4) << t;
  }
  // Beyond saturation the spool heads to u_max, not to the command.
  rig.Reset(0.0);
  rig.Advance(50.0, 0.05);
  EXPECT_NEAR(rig.full_state().spool_P_V, 10.0, 1e-6);
}

std::vector<model::Measurement> MeasureUnderSineCommand(std::uint64_t seed) {
  VirtualRig rig(DefaultRigParams(), {.max_step_s = 2.5e-4, .seed = seed, .ideal_sensors = false});
  rig.Reset(0.0);
  std::vector<model::Measurement> out;
  for (int k = 0; k < 200; ++k) {
    out.push_back(rig.Measure());
    rig.Advance(3.0 * std::sin(0.05 * k), 0.004);
  }
  return out;
}

TEST(VirtualRig, SameSeedGivesIdenticalMeasurementsAndAnotherSeedOtherNoise) {
  const auto a = MeasureUnderSineCommand(7);
  const auto b = MeasureUnderSineCommand(7);
  const auto c = MeasureUnderSineCommand(8);
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].p_P_Pa, b[k].p_P_Pa);
    EXPECT_EQ(a[k].p_N_Pa, b[k].p_N_Pa);
    EXPECT_EQ(a[k].y_m, b[k].y_m);
    EXPECT_EQ(a[k].v_m_s, b[k].v_m_s);
    differing += a[k].p_P_Pa != c[k].p_P_Pa ? 1 : 0;
  }
  // 1 kPa noise against a 15 Pa quantum: almost every sample differs.
  EXPECT_GT(differing, 190);
}

TEST(VirtualRig, SetMassChangesTheDynamics) {
  VirtualRig light(ClosedValveParams(), Ideal());
  VirtualRig heavy(ClosedValveParams(), Ideal());
  heavy.set_mass_kg(54.0);
  light.set_full_state(StateWithDrive(35.0), model::Motion::kStuck);
  heavy.set_full_state(StateWithDrive(35.0), model::Motion::kStuck);
  light.Advance(0.0, 1.0e-3);
  heavy.Advance(0.0, 1.0e-3);
  EXPECT_NEAR(heavy.full_state().v_m_s / light.full_state().v_m_s, 0.5, 1e-3);
  EXPECT_THROW(heavy.set_mass_kg(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace pneumo::rig
