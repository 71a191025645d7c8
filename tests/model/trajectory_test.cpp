#include "pneumo/model/trajectory.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace pneumo::model {
namespace {

using K = Segment::Kind;

TEST(Trajectory, QuinticMoveHasRestAtBothEnds) {
  const Trajectory t(-0.1, {{K::kMove, 0.8, 0.3}});
  const ReferencePoint a = t.At(0.0), b = t.At(0.8);
  EXPECT_DOUBLE_EQ(a.y_m, -0.1);
  EXPECT_DOUBLE_EQ(a.dy_m_s, 0.0);
  EXPECT_DOUBLE_EQ(a.ddy_m_s2, 0.0);
  EXPECT_NEAR(b.y_m, 0.3, 1e-15);
  EXPECT_NEAR(b.dy_m_s, 0.0, 1e-15);
  EXPECT_NEAR(b.ddy_m_s2, 0.0, 1e-15);
  // Jerk at the start is 60 D / T^3.
  EXPECT_NEAR(a.dddy_m_s3, 60.0 * 0.4 / (0.8 * 0.8 * 0.8), 1e-12);
}

TEST(Trajectory, PaperTrajectoryPeaksAtSixTenthsOfAMetrePerSecond) {
  const Trajectory t = PaperTrajectory();
  // -0.125 -> +0.125 m: D = 0.25 m, T = 15 D / (8 * 0.6) = 0.78125 s, peak at T/2 of the move.
  ASSERT_EQ(t.segments().size(), 5u);
  EXPECT_DOUBLE_EQ(t.initial_position_m(), -0.125);
  EXPECT_DOUBLE_EQ(t.segments()[1].duration_s, 0.78125);
  const double mid = t.begin_s(1) + 0.78125 / 2;
  EXPECT_NEAR(t.At(mid).dy_m_s, 0.6, 1e-12);
  EXPECT_NEAR(t.At(mid).y_m, 0.0, 1e-12);
  EXPECT_NEAR(t.At(t.begin_s(3) + 0.78125 / 2).dy_m_s, -0.6, 1e-12);
  // Peak acceleration 10 D / (sqrt(3) T^2) = 2.365 m/s^2 (physics.md §6).
  double peak = 0;
  for (double s = 0; s < t.duration_s(); s += 1e-4) peak = std::max(peak, std::abs(t.At(s).ddy_m_s2));
  EXPECT_NEAR(peak, 10 * 0.25 / (std::sqrt(3.0) * 0.78125 * 0.78125), 1e-4);
  EXPECT_DOUBLE_EQ(t.At(t.duration_s() + 1).y_m, -0.125);
}

TEST(Trajectory, DerivativesMatchFiniteDifferences) {
  const Trajectory t(0.0, {{K::kHold, 0.3, 0.0}, {K::kMove, 1.1, -0.2}, {K::kHold, 0.2, 0.0}});
  const double h = 1e-5;
  for (double s = 0.35; s < 1.35; s += 0.0731) {
    const ReferencePoint r = t.At(s), lo = t.At(s - h), hi = t.At(s + h);
    EXPECT_NEAR((hi.y_m - lo.y_m) / (2 * h), r.dy_m_s, 1e-8);
    EXPECT_NEAR((hi.dy_m_s - lo.dy_m_s) / (2 * h), r.ddy_m_s2, 1e-7);
    EXPECT_NEAR((hi.ddy_m_s2 - lo.ddy_m_s2) / (2 * h), r.dddy_m_s3, 1e-6);
  }
}

TEST(Trajectory, RejectsNonPositiveDurations) {
  EXPECT_THROW(Trajectory(0.0, {{K::kHold, 0.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.0, {{K::kMove, -1.0, 0.1}}), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.0, {}), std::invalid_argument);
  EXPECT_THROW(Trajectory(NAN, {{K::kHold, 1.0, 0.0}}), std::invalid_argument);
}

TEST(Trajectory, SameSegmentsComparesTheReferenceNotItsSpelling) {
  const Trajectory paper = PaperTrajectory();
  EXPECT_TRUE(SameSegments(paper, PaperTrajectory()));
  std::vector<Segment> segments = paper.segments();
  segments[1].duration_s += 1e-9;  // a file's rounding
  EXPECT_TRUE(SameSegments(paper, Trajectory(paper.initial_position_m(), segments)));
  segments[0].to_m = 7.0;  // a hold's target is not used
  EXPECT_TRUE(SameSegments(paper, Trajectory(paper.initial_position_m(), segments)));

  std::vector<Segment> slower = paper.segments();
  slower[1].duration_s *= 1.1;
  EXPECT_FALSE(SameSegments(paper, Trajectory(paper.initial_position_m(), slower)));
  std::vector<Segment> further = paper.segments();
  further[1].to_m += 0.01;
  EXPECT_FALSE(SameSegments(paper, Trajectory(paper.initial_position_m(), further)));
  EXPECT_FALSE(SameSegments(paper, Trajectory(paper.initial_position_m() + 0.01, paper.segments())));
  std::vector<Segment> longer = paper.segments();
  longer.push_back({Segment::Kind::kHold, 1.0, 0.0});
  EXPECT_FALSE(SameSegments(paper, Trajectory(paper.initial_position_m(), longer)));
  EXPECT_TRUE(SameSegments(paper, Trajectory(paper.initial_position_m(), slower), 1.0))
      << "the tolerance is the caller's";
}

}  // namespace
}  // namespace pneumo::model
