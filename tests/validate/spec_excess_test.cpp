// The normalized excess that tune minimizes: value / limit, by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "pneumo/validate/spec.hpp"

namespace pneumo::validate {
namespace {

Rule MaxRule(double max) { return {"r", "max_error_m", std::nullopt, max, ""}; }
Rule MinRule(double min) { return {"r", "sliding_fraction", min, std::nullopt, ""}; }

TEST(RuleExcess, IsTheValueInUnitsOfItsLimit) {
  EXPECT_DOUBLE_EQ(RuleExcess(MaxRule(0.003), 0.0015), 0.5);
  EXPECT_DOUBLE_EQ(RuleExcess(MaxRule(0.003), 0.006), 2.0);
  EXPECT_DOUBLE_EQ(RuleExcess(MinRule(0.9), 0.45), 2.0);   // half the required fraction
  EXPECT_DOUBLE_EQ(RuleExcess(MinRule(0.9), 0.9), 1.0);    // on the limit: met, excess 1
  EXPECT_TRUE(std::isinf(RuleExcess(MinRule(0.9), 0.0)));  // worse than any positive value
  Rule both = MaxRule(2.0);
  both.min = 1.0;
  EXPECT_DOUBLE_EQ(RuleExcess(both, 0.5), 2.0);            // below min: min / value
  EXPECT_DOUBLE_EQ(RuleExcess(both, 1.5), 0.75);
}

TEST(RuleExcess, AZeroLimitIsOnlyMetOrBroken) {
  const Rule end_stops{"end_stops", "end_stop_touched", std::nullopt, 0.0, ""};
  EXPECT_EQ(RuleExcess(end_stops, 0.0), 0.0);
  EXPECT_GT(RuleExcess(end_stops, 1.0), 1.0);
}

TEST(RuleExcess, NonFiniteIsInfinite) {
  EXPECT_TRUE(std::isinf(RuleExcess(MaxRule(0.003), NAN)));
  EXPECT_TRUE(std::isinf(RuleExcess(MaxRule(0.003), INFINITY)));
}

TEST(RuleExcess, AboveOneExactlyWhenTheRuleBreaks) {
  for (double v : {0.0, 0.001, 0.003, 0.0030001, 0.01}) {
    EXPECT_EQ(RuleExcess(MaxRule(0.003), v) > 1.0, !Meets(MaxRule(0.003), v)) << v;
  }
}

TEST(WorstRuleExcess, NamesTheRuleThatBinds) {
  Spec spec;
  spec.rules = {MaxRule(0.003), {"vib", "vibration_rms_m_s", std::nullopt, 0.0045, ""}};
  RunResult run;
  run.metrics.max_error_m = 0.0015;        // 0.5 of its limit
  run.metrics.vibration_rms_m_s = 0.0036;  // 0.8 of its limit
  const WorstExcess w = WorstRuleExcess(spec, run);
  EXPECT_DOUBLE_EQ(w.excess, 0.8);
  EXPECT_EQ(w.rule_index, 1u);
}

}  // namespace
}  // namespace pneumo::validate
