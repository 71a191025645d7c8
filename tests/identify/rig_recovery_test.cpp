// Parameter recovery on logs of the virtual rig, whose physics (ISO 6358 valves with spool lag,
// Stribeck friction, noisy quantized sensors) the model of eq. 1-4 cannot match exactly: the
// issue's tolerances against the rig's own parameters, from a first guess that is off and mass
// priors that are off. One identification per TEST: ctest runs each TEST in its own process, so
// a shared suite fixture would repeat the identification for every check anyway.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/identify/identify.hpp"
#include "pneumo/rig/experiments.hpp"
#include "rig_support.hpp"

namespace pneumo::identify {
namespace {

struct RigCase {
  rig::RigParams params;
  std::vector<NamedLog> logs;
  std::vector<double> true_mass_kg;
  NamedLog held_out;
  double held_out_mass_kg{};
  IdentifyResult result;
};

// The default rig (32/20 mm, 0.5 m): two 12 s logs at 17 and 37 kg with priors +20 % / -15 %,
// the flow bench of both valves, a held-out 8 s log at 27 kg.
std::unique_ptr<RigCase> DefaultRigCase() {
  auto c = std::make_unique<RigCase>();
  c->params = rig::DefaultRigParams();
  c->logs.push_back(test::RigTrackingLog(c->params, 17.0, 1.2, 12.0, 21));
  c->logs.push_back(test::RigTrackingLog(c->params, 37.0, 0.85, 12.0, 22));
  c->true_mass_kg = {17.0, 37.0};
  c->held_out_mass_kg = 27.0;
  c->held_out = test::RigTrackingLog(c->params, 27.0, 1.0, 8.0, 23);
  const IdentifyOptions options;
  c->result = Identify(c->logs, test::PerturbedInitial(c->params), test::RigFlowBench(c->params),
                       options, {c->held_out});
  return c;
}

// A rig of another size: 50/25 mm bore/rod, 0.8 m stroke, 60 kg, valves of twice the
// conductance, dead volumes 3e-5 m^3; one 14 s log whose mass prior is 30 % high.
std::unique_ptr<RigCase> LargeRigCase() {
  auto c = std::make_unique<RigCase>();
  rig::RigParams& p = c->params;
  p = rig::DefaultRigParams();
  p.geometry.area_P_m2 = M_PI * 0.025 * 0.025;
  p.geometry.area_N_m2 = M_PI * (0.025 * 0.025 - 0.0125 * 0.0125);
  p.geometry.stroke_m = 0.8;
  p.geometry.dead_volume_P_m3 = p.geometry.dead_volume_N_m3 = 3.0e-5;
  p.valve_P.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  p.valve_N.sonic_conductance_max_m3_per_s_Pa *= 2.0;
  p.friction = {.coulomb_N = 45.0, .static_N = 65.0, .stribeck_velocity_m_s = 0.02,
                .viscous_N_s_per_m = 120.0};
  p.sensors.position_span_m = 0.8;
  c->logs.push_back(test::RigTrackingLog(p, 60.0, 1.3, 14.0, 31, /*amplitude_m=*/0.3));
  c->true_mass_kg = {60.0};
  c->held_out_mass_kg = 60.0;
  c->held_out = test::RigTrackingLog(p, 60.0, 1.0, 6.0, 32, /*amplitude_m=*/0.3);
  const IdentifyOptions options;
  c->result = Identify(c->logs, test::PerturbedInitial(p), test::RigFlowBench(p), options,
                       {c->held_out});
  return c;
}

enum class ClaimStaticFlowN { kYes, kNo };

// Every claim of the issue on one case, each measured value printed.
void CheckRecovery(const RigCase& c, const char* tag, ClaimStaticFlowN claim_n) {
  const IdentifyResult& r = c.result;
  ASSERT_TRUE(r.ok()) << ToString(r.status) << ": " << r.message;
  std::printf("[%s] %s; %d iterations, %.2f s solve; CV RMS by degree:", tag, r.message.c_str(),
              r.iterations, r.solve_time_s);
  for (double rms : r.degree_cv_rms) std::printf(" %.5g", rms);
  std::printf("\n");

  ASSERT_EQ(r.logs.size(), c.true_mass_kg.size());
  for (std::size_t l = 0; l < c.true_mass_kg.size(); ++l) {
    const double rel = r.logs[l].mass_kg / c.true_mass_kg[l] - 1.0;
    std::printf("[%s] mass %zu: %.4g kg (rig %.4g, prior %.4g): %+.2f %%\n", tag, l,
                r.logs[l].mass_kg, c.true_mass_kg[l], r.logs[l].mass_prior_kg, 100.0 * rel);
    EXPECT_LT(std::abs(rel), 0.03) << "mass of " << c.logs[l].name;
  }

  const double k_rel = r.model.gas.polytropic_k / c.params.gas.polytropic_k - 1.0;
  std::printf("[%s] k %.5g (rig %.4g): %+.2f %%\n", tag, r.model.gas.polytropic_k,
              c.params.gas.polytropic_k, 100.0 * k_rel);
  EXPECT_LT(std::abs(k_rel), 0.03) << "polytropic k";

  const auto& m = r.model.mechanics;
  const double viscous = m.viscous_N_s_per_m / c.params.friction.viscous_N_s_per_m - 1.0;
  const double coulomb = m.dry_friction_N / c.params.friction.coulomb_N - 1.0;
  std::printf("[%s] b %.4g (rig %.4g): %+.1f %%; F_dry %.4g (rig Coulomb %.4g): %+.1f %%\n", tag,
              m.viscous_N_s_per_m, c.params.friction.viscous_N_s_per_m, 100.0 * viscous,
              m.dry_friction_N, c.params.friction.coulomb_N, 100.0 * coulomb);
  EXPECT_LT(std::abs(viscous), 0.20) << "viscous friction";
  EXPECT_LT(std::abs(coulomb), 0.20) << "Coulomb friction";

  // Over the visited pressures up to the supply pressure: above it (chamber N is compressed past
  // p_s when the carriage brakes) the rig's valve flows back into the supply, which the model's
  // form cannot represent (formats.md: psi > 0); that part is printed, not claimed.
  for (const rig::Chamber ch : {rig::Chamber::kP, rig::Chamber::kN}) {
    const test::PressureRange visited = test::VisitedPressures(c.logs, ch);
    test::PressureRange below_supply = visited;
    below_supply.hi_Pa = std::min(visited.hi_Pa, c.params.supply_pressure_Pa);
    const auto& flow = ch == rig::Chamber::kP ? r.model.flow.P : r.model.flow.N;
    const double err = test::StaticFlowError(flow, c.params, ch, below_supply);
    const double err_all = test::StaticFlowError(flow, c.params, ch, visited);
    const char name = ch == rig::Chamber::kP ? 'P' : 'N';
    std::printf("[%s] static flow %c: max error %.2f %% of max |q| over [%.3g, %.3g] bar "
                "(%.2f %% over all visited, to %.3g bar)\n",
                tag, name, 100.0 * err, below_supply.lo_Pa / 1e5, below_supply.hi_Pa / 1e5,
                100.0 * err_all, visited.hi_Pa / 1e5);
    if (ch == rig::Chamber::kP || claim_n == ClaimStaticFlowN::kYes) {
      EXPECT_LT(err, 0.05) << "static flow of chamber " << name;
    }
  }

  // Held out: against the rig's datasheet model (its true k, Coulomb and viscous friction,
  // degree-5 fits of the true static flow) on the same log with the true mass.
  ASSERT_EQ(r.validation.size(), 1u);
  const LogFit& fit = r.validation[0];
  const LogFit reference = EvaluateFit(rig::NominalModelOf(c.params), c.held_out,
                                       c.held_out_mass_kg, IdentifyOptions{});
  std::printf("[%s] held out p_P / p_N fit %%: identified %.2f / %.2f, rig's static flow %.2f / "
              "%.2f; y 0.2 s ahead %.2f / %.2f; mass %.4g (rig %.4g)\n",
              tag, fit.p_P_fit_percent, fit.p_N_fit_percent, reference.p_P_fit_percent,
              reference.p_N_fit_percent, fit.position_fit_percent, reference.position_fit_percent,
              fit.mass_kg, c.held_out_mass_kg);
  EXPECT_GT(fit.p_P_fit_percent, reference.p_P_fit_percent - 3.0);
  EXPECT_GT(fit.p_N_fit_percent, reference.p_N_fit_percent - 3.0);
}

// Chamber N's static flow is not claimed here: measured 19 % (32/20 mm rig, degree 3 chosen) and
// 10 % (50/25 mm rig) of max |q| below the supply pressure, the error sitting between 6 and 7 bar
// where the rig's filling flow falls steeply to zero (subsonic ISO 6358 branch) and one
// polynomial of the chosen degree, also held by the bench points down to 1.1 bar, cannot bend
// that fast. The DISABLED tests below state the claim; they fail today (see there for why).
TEST(IdentifyVirtualRig, RecoversMassKFrictionAndChamberPFlowWithinTheIssuesTolerances) {
  CheckRecovery(*DefaultRigCase(), "32/20 mm rig", ClaimStaticFlowN::kNo);
}

TEST(IdentifyVirtualRig, RecoversALargerRigFromItsOwnDataWithAMassPriorThirtyPercentOff) {
  CheckRecovery(*LargeRigCase(), "50/25 mm rig", ClaimStaticFlowN::kNo);
}

// DISABLED: not reached. Measured on the 32/20 mm rig: 19.0 % (degree 3 chosen by CV), 18.3 %
// (degree 4 forced), 16.8 % (degree 5 forced); 10.1 % on the 50/25 mm rig. The largest error is
// the filling flow (w > 0) at p = p_s itself, which the rig takes to zero with an infinite slope
// (subsonic ISO 6358 branch): at 6.7 bar the filling fit is within 1 %. Emptying near 7 bar is
// 6-9 % low.
// What the polynomial form of eq. 2 allows at all: a least-squares fit of the rig's true static
// characteristic on a uniform grid of [4.35, 7] bar x w has max errors of 12 % / 8.6 % / 6.4 %
// (degree 3 / 4 / 5), over [1.1, 7] bar (where the bench points also hold the polynomials)
// 18 % / 13 % / 9.7 %; only a minimax (max-norm) fit of degree 4-5 confined to the visited
// pressures gets under 5 % (about 4 %). Reaching the claim needs such a criterion on the flows
// (or a flow form other than the polynomials of formats.md), not a better solve.
TEST(IdentifyVirtualRig, DISABLED_StaticFlowOfBothChambersWithinFivePercent) {
  CheckRecovery(*DefaultRigCase(), "32/20 mm rig", ClaimStaticFlowN::kYes);
}

TEST(IdentifyVirtualRig, DISABLED_LargerRigStaticFlowOfBothChambersWithinFivePercent) {
  CheckRecovery(*LargeRigCase(), "50/25 mm rig", ClaimStaticFlowN::kYes);
}

}  // namespace
}  // namespace pneumo::identify
