// Gains from the search satisfy eq. 18 with the certified bounds, NLopt and Ipopt agree, and the
// paper's 200 / 7000 / 15 fail on saturation.
#include <cmath>

#include <gtest/gtest.h>

#include "pneumo/model/trajectory.hpp"
#include "pneumo/synthesize/synthesize.hpp"
#include "support/paper_model.hpp"

namespace pneumo::synthesize {
namespace {

// A small box on a slow, short move: gains exist at 10 V.
model::UncertaintyBox SmallBox() {
  model::UncertaintyBox box;
  box.mass_rel = 0.1;
  box.psi_rel = 0.02;
  box.phi_rel = 0.02;
  box.viscous_rel = 0.1;
  box.dry_friction_rel = 0.1;
  box.dry_friction_rate_N_per_s = 20.0;
  return box;
}
model::Trajectory SlowMove() {
  return model::Trajectory(-0.02, {{model::Segment::Kind::kHold, 0.5, 0.0},
                                   {model::Segment::Kind::kMove, 2.0, 0.02},
                                   {model::Segment::Kind::kHold, 0.5, 0.0}});
}

SynthesizeOptions TubeOptionsForTest() {
  SynthesizeOptions o;
  o.domain_kind = DomainKind::kTube;
  o.tube.slice_s = 0.5;
  o.tube.pressure_margin_Pa = 0.2e5;
  o.tube.velocity_margin_m_s = 0.02;
  return o;
}

TEST(GainSearch, SynthesizedGainsMeetEq18WithTheCertifiedBounds) {
  const model::Model nominal = test::PaperModel();
  const SynthesizeResult r = Synthesize(nominal, SmallBox(), SlowMove(), TubeOptionsForTest());
  ASSERT_TRUE(r.found) << r.message;
  const Certificate& c = r.certificate;
  const double C = c.bounds.C.upper, K_m = c.bounds.K_m.lower, K_M = c.bounds.K_M.upper;
  const auto& g = r.gains.controller;
  EXPECT_GT(g.alpha_m, C / K_m);
  EXPECT_GT(K_m * g.alpha_M - C, K_M * g.alpha_m + C);
  EXPECT_GT(g.alpha_M, g.alpha_m);
  EXPECT_LE(c.u_peak.upper, g.u_max_V);
  EXPECT_TRUE(r.gains.certificate.at("holds").get<bool>());
  EXPECT_EQ(r.gains.certificate.at("method"), "interval-branch-and-bound");
}

TEST(GainSearch, NloptAndIpoptAgree) {
  GainModel gm;
  gm.lambda_per_s = {2, 5, 10, 20, 40};
  gm.C = {30, 33, 40, 55, 90};     // convex in lambda, as C(lambda) is
  gm.U = {3.0, 2.6, 2.5, 2.9, 4.0};
  gm.Q = 0.02;
  gm.K_m = 0.8;
  gm.K_M = 1.25;
  for (Objective objective : {Objective::kAccuracy, Objective::kEffort}) {
    GainSearchOptions o;
    o.objective = objective;
    o.solver = Solver::kNlopt;
    const GainSearchResult a = SearchGains(gm, o);
    o.solver = Solver::kIpopt;
    const GainSearchResult b = SearchGains(gm, o);
    ASSERT_TRUE(a.feasible && b.feasible);
    EXPECT_TRUE(a.converged) << a.status;
    EXPECT_TRUE(b.converged) << b.status;
    EXPECT_NEAR(a.lambda_per_s, b.lambda_per_s, 1e-3 * a.lambda_per_s);
    EXPECT_NEAR(a.alpha_M, b.alpha_M, 1e-3 * a.alpha_M);
    EXPECT_NEAR(a.alpha_m, b.alpha_m, 1e-3 * a.alpha_m);
    EXPECT_NEAR(a.objective, b.objective, 1e-3 * a.objective);
  }
}

TEST(GainSearch, AccuracyOptimumMatchesAHandScan) {
  // With the minimal alphas, objective(lambda) = (C + K_M alpha_M(C)) tau^2 / lambda on the chord
  // model, subject to U(lambda) + Q alpha_M <= 10 V: scan it by hand and compare.
  GainModel gm;
  gm.lambda_per_s = {2, 5, 10, 20, 40};
  gm.C = {30, 33, 40, 55, 90};
  gm.U = {3.0, 2.6, 2.5, 2.9, 4.0};
  gm.Q = 0.02;
  gm.K_m = 0.8;
  gm.K_M = 1.25;
  GainSearchOptions o;
  double best = 1e300, best_lambda = 0;
  for (double lambda = 2; lambda <= 40; lambda += 1e-3) {
    std::size_t i = 0;
    while (i + 2 < gm.lambda_per_s.size() && lambda > gm.lambda_per_s[i + 1]) ++i;
    const double t = (lambda - gm.lambda_per_s[i]) / (gm.lambda_per_s[i + 1] - gm.lambda_per_s[i]);
    const double C = gm.C[i] + t * (gm.C[i + 1] - gm.C[i]);
    const double am = 1.1 * C / gm.K_m, aM = (1.1 * (gm.K_M * am + C) + C) / gm.K_m;
    const double U = gm.U[i] + t * (gm.U[i + 1] - gm.U[i]);
    if (U + gm.Q * aM > 10.0) continue;
    const double f = (C + gm.K_M * aM) * 0.004 * 0.004 / lambda;
    if (f < best) best = f, best_lambda = lambda;
  }
  const GainSearchResult r = SearchGains(gm, o);
  EXPECT_NEAR(r.lambda_per_s, best_lambda, 0.01);
  EXPECT_NEAR(r.objective, best, 1e-5 * best);  // the scan steps 1e-3 in lambda
  EXPECT_LE(r.objective, best * (1 + 1e-9));
}

TEST(CheckGains, PaperGainsFailOnSaturation) {
  const model::Model nominal = test::PaperModel();
  const Domain domain = PaperDomain(nominal, model::PaperTrajectory(0.5));
  model::ControllerSettings paper;
  paper.alpha_m = 200;
  paper.alpha_M = 7000;
  paper.lambda_per_s = 15;
  const Certificate c = Certify(nominal, {}, 1.0, domain, paper, {});
  EXPECT_FALSE(c.holds);
  // alpha_M / B0 alone: B0 is a few m/s^3 per V, so thousands of volts.
  EXPECT_GT(c.u_peak_V, 100 * paper.u_max_V);
  EXPECT_GE(c.u_peak_V, paper.alpha_M * 0.0 + c.u_peak.lower);
}

}  // namespace
}  // namespace pneumo::synthesize
