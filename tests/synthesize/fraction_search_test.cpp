// An infeasible full box is detected, and the largest feasible fraction from bisection matches a
// brute-force scan of the same predicate.
#include <gtest/gtest.h>

#include "pneumo/synthesize/synthesize.hpp"
#include "support/paper_model.hpp"

namespace pneumo::synthesize {
namespace {

TEST(FractionSearch, BisectionMatchesABruteForceScan) {
  const model::Model nominal = test::PaperModel();
  const model::Trajectory slow(-0.02, {{model::Segment::Kind::kHold, 0.5, 0.0},
                                       {model::Segment::Kind::kMove, 2.0, 0.02},
                                       {model::Segment::Kind::kHold, 0.5, 0.0}});
  SynthesizeOptions o;
  o.tube.slice_s = 0.5;
  o.tube.pressure_margin_Pa = 0.2e5;
  o.tube.velocity_margin_m_s = 0.02;
  o.lambda_grid_per_s = {2.0, 5.0, 10.0, 20.0};
  o.bounds.global_evaluations = 1000;
  model::UncertaintyBox box;  // Table I: infeasible in full at 10 V
  box.dry_friction_rate_N_per_s = 200.0;
  const Domain domain = TubeDomain(nominal, box, slow, o.tube);
  const NominalPart part = ComputeNominalPart(nominal, domain, o);
  auto feasible = [&](double f) { return CheckFraction(nominal, box, f, domain, part, o).feasible; };
  ASSERT_FALSE(feasible(1.0));
  ASSERT_TRUE(feasible(0.0));
  const double rho = LargestFeasibleFraction(feasible, 0.01);
  double scan = 0.0;
  for (int i = 0; i <= 50; ++i)
    if (feasible(i / 50.0)) scan = i / 50.0;
  EXPECT_GE(rho, scan - 0.01);
  EXPECT_LT(rho, scan + 0.02 + 0.01);
  EXPECT_GT(rho, 0.0);
  EXPECT_LT(rho, 1.0);
}

}  // namespace
}  // namespace pneumo::synthesize
