// The ISO 6358 valve law against values derived by hand from physics.md §3.
#include "pneumo/rig/iso_valve.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pneumo::rig {
namespace {

constexpr double kSupply = 7.0e5;
constexpr double kExhaust = 1.0e5;
constexpr double kT = 293.15;  // = reference temperature: sqrt(T0 / T) = 1

ValveParams NoLeakValve() {
  ValveParams v;
  v.leakage_fraction = 0.0;
  return v;
}

TEST(IsoValve, FullOpenFillingFlowVanishesAtSupplyPressure) {
  const ValveParams v = NoLeakValve();
  EXPECT_EQ(ValveMassFlow(v, /*spool_V=*/10.0, kSupply, kSupply, kExhaust, kT), 0.0);
  // Just below the supply pressure it fills slowly, linearly in the pressure drop (laminar zone):
  // r = 0.9999, f = f(0.995) (1 - r) / 0.005 = 0.1193092 * 0.02, q = 8.295e-3 f = 1.97934e-5.
  const double q = ValveMassFlow(v, 10.0, kSupply * (1.0 - 1e-4), kSupply, kExhaust, kT);
  EXPECT_NEAR(q, 1.97934e-5, 1e-10);
}

TEST(IsoValve, FullOpenEmptyingFlowVanishesAtExhaustPressure) {
  const ValveParams v = NoLeakValve();
  EXPECT_EQ(ValveMassFlow(v, /*spool_V=*/-10.0, kExhaust, kSupply, kExhaust, kT), 0.0);
  EXPECT_LT(ValveMassFlow(v, -10.0, kExhaust * (1.0 + 1e-4), kSupply, kExhaust, kT), 0.0);
}

TEST(IsoValve, ChokedFillingFlowIsConductanceTimesDensityTimesSupply) {
  const ValveParams v = NoLeakValve();
  // C rho0 p_s = 1e-8 * 1.185 * 7e5 = 8.295e-3 kg/s for every p / p_s <= b = 0.3.
  for (double p : {0.5e5, 1.0e5, 1.4e5, 0.3 * kSupply}) {
    EXPECT_NEAR(ValveMassFlow(v, 10.0, p, kSupply, kExhaust, kT), 8.295e-3, 1e-15) << p;
  }
  // Half open: half the conductance.
  EXPECT_NEAR(ValveMassFlow(v, 5.0, 1.0e5, kSupply, kExhaust, kT), 4.1475e-3, 1e-15);
}

TEST(IsoValve, SubsonicFlowMatchesTheIsoFormula) {
  // p_s = 7 bar into 5 bar through C = 1e-9: r = 5/7, ((r - 0.3) / 0.7)^2 = 0.350271,
  // f = sqrt(0.649729) = 0.8060577, G = 1e-9 * 1.185 * 7e5 * f = 6.686250e-4 kg/s
  // (physics.md §3 table: psi(5 bar, +1) = 6.69e-4).
  EXPECT_NEAR(RestrictionMassFlow(ValveParams{}, 1.0e-9, kSupply, 5.0e5, kT), 6.686250e-4, 1e-9);
}

TEST(IsoValve, FlowFunctionIsContinuousAcrossTheCriticalRatio) {
  const double b = 0.3;
  const double eps = 1e-9;
  EXPECT_EQ(IsoFlowFunction(b, b, 0.995), 1.0);
  // sqrt(1 - (eps / 0.7)^2) = 1 - O(eps^2).
  EXPECT_NEAR(IsoFlowFunction(b + eps, b, 0.995), 1.0, 1e-15);
  EXPECT_EQ(IsoFlowFunction(b - eps, b, 0.995), 1.0);
}

TEST(IsoValve, FlowFunctionIsContinuousAcrossTheLaminarRatio) {
  const double b = 0.3;
  const double rl = 0.995;
  // f(rl) = sqrt(1 - (0.695 / 0.7)^2) = sqrt(0.0142347) = 0.1193092.
  const double f_rl = std::sqrt(1.0 - (0.695 / 0.7) * (0.695 / 0.7));
  EXPECT_NEAR(f_rl, 0.1193092, 1e-7);
  EXPECT_NEAR(IsoFlowFunction(rl, b, rl), f_rl, 1e-15);
  // Slopes are ~12 (subsonic) and f(rl) / (1 - rl) ~ 24 (laminar): a jump would show above 1e-7.
  const double eps = 1e-9;
  EXPECT_NEAR(IsoFlowFunction(rl - eps, b, rl), IsoFlowFunction(rl + eps, b, rl), 1e-7);
  // Linear down to zero at ratio 1.
  EXPECT_NEAR(IsoFlowFunction(0.5 * (rl + 1.0), b, rl), 0.5 * f_rl, 1e-12);
  EXPECT_EQ(IsoFlowFunction(1.0, b, rl), 0.0);
}

TEST(IsoValve, ReversedPressureDropReversesTheFlow) {
  const ValveParams v;
  EXPECT_LT(RestrictionMassFlow(v, 1.0e-9, 5.0e5, 7.0e5, kT), 0.0);
  EXPECT_EQ(RestrictionMassFlow(v, 1.0e-9, 5.0e5, 7.0e5, kT),
            -RestrictionMassFlow(v, 1.0e-9, 7.0e5, 5.0e5, kT));
  // A chamber above the supply (compressed) flows back into it through an open valve.
  EXPECT_LT(ValveMassFlow(v, 10.0, 7.5e5, kSupply, kExhaust, kT), 0.0);
}

TEST(IsoValve, LeakageAtNullEmptiesAChamberAtSupplyPressure) {
  const ValveParams v;  // C_leak = 1.5e-10
  // At p = p_s only the exhaust edge flows, choked (1/7 < 0.3): -1.5e-10 * 1.185 * 7e5.
  EXPECT_NEAR(ValveMassFlow(v, 0.0, kSupply, kSupply, kExhaust, kT), -1.24425e-4, 1e-12);
  // At p = p_e only the supply edge flows, choked: +1.5e-10 * 1.185 * 7e5.
  EXPECT_NEAR(ValveMassFlow(v, 0.0, kExhaust, kSupply, kExhaust, kT), 1.24425e-4, 1e-12);
  // physics.md §3 table: phi(4 bar) = 4.36e-5 (1.146903e-4 in, 7.11e-5 out).
  EXPECT_NEAR(ValveMassFlow(v, 0.0, 4.0e5, kSupply, kExhaust, kT), 4.35903e-5, 1e-9);
}

TEST(IsoValve, SpoolBeyondSaturationActsAsFullyOpen) {
  const ValveParams v = NoLeakValve();
  EXPECT_EQ(ValveMassFlow(v, 25.0, 1.0e5, kSupply, kExhaust, kT),
            ValveMassFlow(v, 10.0, 1.0e5, kSupply, kExhaust, kT));
}

TEST(IsoValve, DefaultValvesDifferAsSpecified) {
  const RigParams p = DefaultRigParams();
  EXPECT_EQ(p.valve_P.critical_ratio, 0.3);
  EXPECT_EQ(p.valve_N.critical_ratio, 0.32);
  EXPECT_DOUBLE_EQ(p.valve_N.sonic_conductance_max_m3_per_s_Pa,
                   0.96 * p.valve_P.sonic_conductance_max_m3_per_s_Pa);
  EXPECT_EQ(p.valve_N.leakage_fraction, 0.015);
  EXPECT_EQ(p.valve_N.spool_time_constant_s, 0.002);
}

}  // namespace
}  // namespace pneumo::rig
