// The report figures' helpers: which stretch the control figure zooms on, and axis ranges that
// hold a spec limit.
#include "report_figures.hpp"

#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace pneumo::validate::detail {
namespace {

using ::testing::HasSubstr;

// u at 4 ms: quiet everywhere but a burst of +-3 V switching over 0.4 s from t = 1.2 s.
TEST(MostSwitchingWindow, FindsTheBurstOfSwitching) {
  std::vector<double> t, u;
  for (int k = 0; k < 750; ++k) {
    t.push_back(0.004 * k);
    const bool burst = t.back() >= 1.2 - 1e-9 && t.back() < 1.6 - 1e-9;
    u.push_back(burst ? (k % 2 ? 3.0 : -3.0) : 0.001 * k);
  }
  const Window w = MostSwitchingWindow(t, u, 0.25);
  EXPECT_NEAR(w.to_s - w.from_s, 0.252, 1e-9);  // 63 samples of 4 ms, the nearest to 0.25 s
  EXPECT_GE(w.from_s, 1.2 - 1e-9);
  EXPECT_LE(w.to_s, 1.6 + 1e-9);
}

TEST(MostSwitchingWindow, IsTheWholeTraceWhenShorter) {
  const Window w = MostSwitchingWindow({0.0, 0.004, 0.008}, {1.0, -1.0, 1.0}, 0.25);
  EXPECT_EQ(w.from_s, 0.0);
  EXPECT_EQ(w.to_s, 0.008);
}

TEST(RangeWithLimit, HoldsTheLimitAboveOrAmongTheData) {
  const AxisRange above = RangeWithLimit(0.1, 0.6, LimitLine{3.0, "mm"}, false);
  EXPECT_EQ(above.lo, 0.0);
  EXPECT_NEAR(above.hi, 3.24, 1e-12);
  const AxisRange among = RangeWithLimit(0.1, 6.0, LimitLine{3.0, "mm"}, false);
  EXPECT_NEAR(among.hi, 6.48, 1e-12);
  const AxisRange log_axis = RangeWithLimit(0.5, 40.0, LimitLine{0.2, "mm"}, true);
  EXPECT_LT(log_axis.lo, 0.2);
  EXPECT_GT(log_axis.hi, 40.0);
}

TEST(MarginText, StatesTheMarginOrTheRunsAbove) {
  EXPECT_EQ(MarginText({0.2, 0.75, 0.5}, LimitLine{3.0, "mm"}), "worst 0.75 mm, 25 % of the 3 mm limit (margin 2.25 mm)");
  EXPECT_EQ(MarginText({0.2, 4.0, 3.5}, LimitLine{3.0, "mm"}), "2 of 3 above the 3 mm limit, worst 4 mm");
}

// Data in the left tenth of the axis: an inset repeats them on their own range.
TEST(HistogramFigure, InsetWhenTheLimitSquashesTheData) {
  HistogramInput in{"h.dat", "t", "x [mm]", {0.2, 0.3}, LimitLine{3.0, "mm"}, false};
  EXPECT_THAT(HistogramFigure(in), HasSubstr("set multiplot"));
  in.values = {1.0, 2.5};
  EXPECT_THAT(HistogramFigure(in), ::testing::Not(HasSubstr("set multiplot")));
}

}  // namespace
}  // namespace pneumo::validate::detail
