// Percentiles, worst runs and the 2-sliding metrics on hand-made data.
#include "pneumo/validate/aggregates.hpp"

#include <gtest/gtest.h>

#include "pneumo/validate/metric_table.hpp"
#include "pneumo/validate/metrics.hpp"

namespace pneumo::validate {
namespace {

TEST(Aggregates, PercentilesInterpolateBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(Percentile({3, 1, 2, 4, 5}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, 0.95), 10.5);
  EXPECT_DOUBLE_EQ(Percentile({7}, 0.99), 7.0);
  EXPECT_DOUBLE_EQ(Percentile({}, 0.5), 0.0);
}

TEST(Aggregates, EveryMetricWithItsMaxAndTheWorstRuns) {
  std::vector<RunRecord> runs(6);
  const double errors[6] = {1e-3, 4e-3, 2e-3, 4e-3, 0.5e-3, 3e-3};
  for (std::size_t i = 0; i < 6; ++i) {
    runs[i].sample.index = i;
    runs[i].result.metrics.max_error_m = errors[i];
    runs[i].result.metrics.du_rms_V = 0.1 * static_cast<double>(i);
  }
  runs[4].result.stopped_at_end_stop = true;
  const Aggregates a = Aggregate(runs, 3);
  EXPECT_EQ(a.metrics.size(), MetricTable().size());
  EXPECT_EQ(SummaryOf(a, "max_error_m").max, 4e-3);
  EXPECT_EQ(SummaryOf(a, "max_error_m").max_index, 1u);  // lowest index on a tie
  EXPECT_EQ(SummaryOf(a, "du_rms_V").max_index, 5u);
  EXPECT_EQ(SummaryOf(a, "end_stop_touched").max, 1.0);
  EXPECT_EQ(a.worst_by_error, (std::vector<std::size_t>{1, 3, 5}));
  EXPECT_THROW(SummaryOf(a, "nope"), std::out_of_range);
}

TEST(SlidingMetrics, TimeToReachTheBandAndTheFractionInIt) {
  using model::Segment;
  const model::Trajectory traj(0.0, {{Segment::Kind::kHold, 1.0, 0.0}});
  MetricsAccumulator acc(traj, MetricsOptions{.steady_window_s = 0.5, .sliding_band_m_s = 0.01});
  const double s[8] = {0.0, 0.02, -0.05, 0.005, 0.03, 0.001, -0.002, 0.0};
  for (int k = 0; k < 8; ++k) acc.Add(0.1 * k, 0.0, 0.0, 0.0, false, s[k]);
  const Metrics m = acc.Finish(0.1);
  EXPECT_NEAR(m.time_to_2sliding_s, 0.5, 1e-12);  // last outside at t = 0.4
  EXPECT_DOUBLE_EQ(m.sliding_fraction, 5.0 / 8.0);
  acc.Reset();
  acc.Add(0.0, 0.0, 0.0, 0.0, false, 0.0);
  EXPECT_EQ(acc.Finish(0.1).time_to_2sliding_s, 0.0);
}

}  // namespace
}  // namespace pneumo::validate
