#include "pneumo/runtime/supervisor.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "support/paper_model.hpp"

namespace pneumo::runtime {
namespace {

class SupervisorTest : public ::testing::Test {
 protected:
  SafetyLimits limits_ = DefaultSafetyLimits(test::PaperModel());
  Supervisor supervisor_{limits_};
  int k_ = 0;

  // A plausible sample, different every time (like a noisy sensor).
  model::Measurement Next() {
    ++k_;
    return {.t_s = 0.004 * k_, .p_P_Pa = 4.0e5 + 17.0 * k_, .p_N_Pa = 4.5e5 - 13.0 * k_,
            .y_m = 0.01 + 1e-5 * k_, .v_m_s = 0.1, .status = 0};
  }
  Trip CheckNext(double u_V = 1.0) { return supervisor_.Check(Next(), 1, false, u_V); }
};

TEST_F(SupervisorTest, DefaultsComeFromTheModel) {
  EXPECT_DOUBLE_EQ(limits_.position_limit_m, 0.225);  // 5 % of the stroke inside the end stops
  EXPECT_DOUBLE_EQ(limits_.min_pressure_Pa, 0.7e5);
  EXPECT_DOUBLE_EQ(limits_.max_pressure_Pa, 7.3e5);
}

TEST_F(SupervisorTest, PlausibleSamplesPass) {
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(CheckNext()) << i;
}

TEST_F(SupervisorTest, TripsOnEachLimit) {
  struct Case {
    void (*spoil)(model::Measurement*);
    TripReason reason;
  };
  const Case cases[] = {
      {[](model::Measurement* m) { m->p_P_Pa = 0.5e5; }, TripReason::kPressureLow},
      {[](model::Measurement* m) { m->p_N_Pa = 7.5e5; }, TripReason::kPressureHigh},
      {[](model::Measurement* m) { m->y_m = -0.235; }, TripReason::kPositionLimit},
      {[](model::Measurement* m) { m->v_m_s = 1.6; }, TripReason::kVelocityLimit},
      {[](model::Measurement* m) { m->y_m = std::numeric_limits<double>::quiet_NaN(); },
       TripReason::kNonFiniteSensor},
      {[](model::Measurement* m) { m->status = model::kStatusEndStop; }, TripReason::kEndStop},
      {[](model::Measurement* m) { m->status = model::kStatusSensorFault; },
       TripReason::kBenchSensorFault},
      {[](model::Measurement* m) { m->status = model::kStatusWatchdog; },
       TripReason::kBenchWatchdog},
  };
  for (const Case& c : cases) {
    supervisor_.Reset();
    ASSERT_FALSE(CheckNext());
    model::Measurement m = Next();
    c.spoil(&m);
    EXPECT_EQ(supervisor_.Check(m, 1, false, 0.0).reason, c.reason) << Describe(c.reason);
  }
}

TEST_F(SupervisorTest, FrozenSensorsTripAtTheThirdIdenticalSample) {
  ASSERT_FALSE(CheckNext());
  model::Measurement frozen = Next();
  ASSERT_FALSE(supervisor_.Check(frozen, 1, false, 1.0));  // 1st
  frozen.y_m += 1e-5;
  ASSERT_FALSE(supervisor_.Check(frozen, 1, false, 1.0));  // 2nd identical pressures
  frozen.y_m += 1e-5;
  EXPECT_EQ(supervisor_.Check(frozen, 1, false, 1.0).reason, TripReason::kFrozenSensors);
}

TEST_F(SupervisorTest, OneFrozenPressureTripsAtTheSixthIdenticalSample) {
  model::Measurement m = Next();
  Trip trip;
  int samples = 0;
  for (; samples < 10 && !trip; ++samples) {
    m.p_N_Pa += 20.0;  // p_P stays, p_N moves
    trip = supervisor_.Check(m, 1, false, 1.0);
  }
  EXPECT_EQ(trip.reason, TripReason::kFrozenPressure);
  EXPECT_EQ(samples, 6);
}

TEST_F(SupervisorTest, AFrozenPositionTripsOnlyWhileCommandingMotion) {
  model::Measurement m = Next();
  for (int i = 0; i < 100; ++i) {  // at rest, small command: a stuck carriage is fine
    m.p_P_Pa += 11.0;
    m.p_N_Pa -= 7.0;
    ASSERT_FALSE(supervisor_.Check(m, 1, false, 0.5)) << i;
  }
  Trip trip;
  int samples = 0;
  while (!trip && samples < 100) {
    m.p_P_Pa += 11.0;
    m.p_N_Pa -= 7.0;
    trip = supervisor_.Check(m, 1, false, 5.0);
    ++samples;
  }
  EXPECT_EQ(trip.reason, TripReason::kFrozenPosition);
  EXPECT_EQ(samples, limits_.frozen_position_samples - 1);
}

TEST_F(SupervisorTest, RidesThroughTwoMissingSamplesAndTripsOnTheThird) {
  ASSERT_FALSE(CheckNext());
  EXPECT_FALSE(supervisor_.Missing());
  EXPECT_FALSE(supervisor_.Missing());
  EXPECT_FALSE(supervisor_.Check(Next(), 3, false, 1.0));  // resumes, the count restarts
  EXPECT_FALSE(supervisor_.Missing());
  EXPECT_FALSE(supervisor_.Missing());
  EXPECT_EQ(supervisor_.Missing().reason, TripReason::kMissingSamples);
}

TEST_F(SupervisorTest, TripsWhenTheLinkLosesMoreThanTenPercent) {
  // One sample lost in every 10: rides through.
  for (int i = 0; i < 200; ++i) ASSERT_FALSE(supervisor_.Check(Next(), i % 10 == 0 ? 2 : 1, false, 1.0)) << i;
  // One in 5 (20 %): trips within the 50-sample window.
  Trip trip;
  int i = 0;
  for (; i < 60 && !trip; ++i) trip = supervisor_.Check(Next(), i % 5 == 0 ? 2 : 1, false, 1.0);
  EXPECT_EQ(trip.reason, TripReason::kLinkLoss);
  EXPECT_LT(i, 50);
}

TEST_F(SupervisorTest, RidesThroughLateSamplesButNotARunOfThem) {
  EXPECT_FALSE(supervisor_.Check(Next(), 1, true, 1.0));
  EXPECT_FALSE(CheckNext());
  for (int i = 1; i < limits_.max_consecutive_late; ++i)
    ASSERT_FALSE(supervisor_.Check(Next(), 1, true, 1.0)) << i;
  EXPECT_EQ(supervisor_.Check(Next(), 1, true, 1.0).reason, TripReason::kLateSamples);
}

TEST_F(SupervisorTest, ASeqJumpIsSeqRunningAheadOfTheClock) {
  EXPECT_FALSE(supervisor_.CheckSeqJump(10, 11, 1, 1));
  EXPECT_FALSE(supervisor_.CheckSeqJump(10, 11, 1, 0)) << "a sample arriving early";
  EXPECT_FALSE(supervisor_.CheckSeqJump(10, 23, 13, 13)) << "a host stall: the queue drained";
  EXPECT_FALSE(supervisor_.CheckSeqJump(10, 19, 9, 1));
  const Trip jump = supervisor_.CheckSeqJump(10, 100010, 100000, 1);
  EXPECT_EQ(jump.reason, TripReason::kSeqJump);
  EXPECT_EQ(jump.seq_from, 10u);
  EXPECT_EQ(jump.seq_to, 100010u);
}

}  // namespace
}  // namespace pneumo::runtime
