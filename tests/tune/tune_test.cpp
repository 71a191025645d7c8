// Tune's objective and search on a short trajectory (cheap enough for the sanitizer builds).
#include <gtest/gtest.h>

#include <cmath>

#include "pneumo/tune/tune.hpp"
#include "pneumo/validate/monte_carlo.hpp"
#include "support/paper_model.hpp"

namespace pneumo::tune {
namespace {

validate::Scenario ShortScenario() {
  validate::Scenario s;
  s.gains.model = test::PaperModel();
  s.gains.controller = {"twisting", 20.0, 80.0, 30.0, 0.004, 10.0};
  // 5 cm in 0.5 s between short holds: 1.2 s, 300 samples.
  s.trajectory = model::Trajectory(0.0, {{model::Segment::Kind::kHold, 0.2, 0.0},
                                         {model::Segment::Kind::kMove, 0.5, 0.05},
                                         {model::Segment::Kind::kHold, 0.5, 0.0}});
  s.box = validate::ScaledBox(model::UncertaintyBox{}, 0.2);
  return s;
}

validate::Spec TrackingSpec() {
  validate::Spec spec;
  spec.rules = {{"max_tracking_error", "max_error_m", std::nullopt, 0.003, ""},
                {"chattering", "vibration_rms_m_s", std::nullopt, 0.0045, ""}};
  return spec;
}

TEST(TuneEvaluate, IsTheWorstExcessOverTheSetForAnyThreadCount) {
  const validate::Scenario base = ShortScenario();
  const auto set = InitialScenarios(base.box, 3, 7);
  ASSERT_EQ(set.size(), 1 + validate::kCornerCount + 3);
  EXPECT_EQ(set.front().kind, validate::SampleKind::kNominal);
  const validate::Spec spec = TrackingSpec();
  const model::ControllerSettings g{"twisting", 15.0, 60.0, 20.0, 0.004, 10.0};
  const Evaluation one = Evaluate(base, g, set, spec, 1);
  const Evaluation two = Evaluate(base, g, set, spec, 2);
  EXPECT_EQ(one.objective, two.objective);  // common random numbers: a function of the gains
  EXPECT_EQ(one.worst_scenario, two.worst_scenario);

  // The same maximum, run by run, with the law and simulator of validate's RunPoint.
  validate::Scenario s = base;
  s.gains.controller = g;
  model::TwistingLaw law(s.gains);
  validate::ClosedLoopSimulator sim(s.trajectory, s.metrics);
  double worst = -1.0;
  for (const validate::Sample& sample : set) {
    const validate::RunResult r = validate::RunPoint(s, sample.perturbation, sample.sensor_seed, &sim, &law);
    worst = std::max({worst, r.metrics.max_error_m / 0.003, r.metrics.vibration_rms_m_s / 0.0045});
  }
  EXPECT_DOUBLE_EQ(one.objective, worst);
}

TEST(Tune, StaysInItsBoundsAndBudgetAndReportsTheObjectiveOfItsGains) {
  const validate::Scenario base = ShortScenario();
  TuneOptions o;
  o.spec = TrackingSpec();
  o.lhs_scenarios = 2;
  o.threads = 2;
  o.global_evaluations = 7;
  o.local_evaluations = 3;
  o.falsify_budget = 8;
  o.falsify_batch = 4;
  o.max_rounds = 2;
  const std::size_t set = 1 + validate::kCornerCount + 2;
  o.budget = 14 * set;
  o.start = model::ControllerSettings{"twisting", 20.0, 80.0, 30.0, 0.004, 10.0};
  const TuneResult r = Tune(base, o);
  EXPECT_GE(r.gains.alpha_m, o.bounds.alpha_m_min);
  EXPECT_LE(r.gains.alpha_m, o.bounds.alpha_m_max * (1 + 1e-12));
  EXPECT_GT(r.gains.alpha_M, r.gains.alpha_m * o.bounds.ratio_min * (1 - 1e-12));
  EXPECT_GE(r.gains.lambda_per_s, o.bounds.lambda_min_per_s * (1 - 1e-12));
  EXPECT_EQ(r.gains.sample_time_s, 0.004);
  EXPECT_LE(r.simulations, o.budget + r.scenarios.size());  // + the final evaluation
  EXPECT_FALSE(r.stop_reason.empty());
  ASSERT_FALSE(r.rounds.empty());
  // What it reports is what its gains do on its final set, and never worse than the start.
  const Evaluation check = Evaluate(base, r.gains, r.scenarios, o.spec, 1);
  EXPECT_EQ(check.objective, r.final.objective);
  ASSERT_TRUE(r.start_objective.has_value());
  const auto initial = InitialScenarios(base.box, 2, validate::SampleSeed(o.seed, 0x74756e65));
  EXPECT_EQ(*r.start_objective, Evaluate(base, *o.start, initial, o.spec, 1).objective);
  EXPECT_LE(r.rounds.front().objective, *r.start_objective);
}

TEST(Tune, RefusesUnusableOptions) {
  const validate::Scenario base = ShortScenario();
  TuneOptions o;
  EXPECT_THROW(Tune(base, o), std::invalid_argument);  // no rules
  o.spec = TrackingSpec();
  o.bounds.ratio_min = 1.0;                             // alpha_M > alpha_m is required
  EXPECT_THROW(Tune(base, o), std::invalid_argument);
  o.bounds = {};
  o.budget = 10;                                        // not one evaluation of 153 scenarios
  EXPECT_THROW(Tune(base, o), std::invalid_argument);
}

}  // namespace
}  // namespace pneumo::tune
