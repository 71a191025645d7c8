// Braking after a trip, on the in-process virtual rig in simulated time: the carriage's true
// state comes from the rig, so "at rest" and "travel" are the rig's, not the controller's view.
#include <cmath>
#include <memory>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/runtime/controller.hpp"
#include "pneumo/runtime/session.hpp"
#include "runtime/counting_new.hpp"
// GCC 12 reports a dangling pointer in Rig's inlined constructor here that is not there (Rig
// holds its parts by value; ASan runs this test): a known false positive of -Wdangling-pointer.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#include "runtime/faulty_plant.hpp"
#pragma GCC diagnostic pop
#include "runtime/runtime_test_support.hpp"

namespace pneumo::runtime {
namespace {

using ::testing::HasSubstr;

struct Outcome {
  RunReport report;
  std::vector<model::State> trace;  // true state after each period, then 1 s with valves at null
  std::size_t controlled{};         // periods under the controller
};

Outcome RunOn(Rig* rig, bool brake, const SafetyLimits* limits = nullptr) {
  Outcome o;
  rig->plant.trace = &o.trace;
  InProcessBench bench = rig->Bench(-0.125);
  SessionOptions options;
  options.gate.allow_unverified = true;
  options.controller.brake.enabled = brake;
  if (limits != nullptr) {
    options.use_custom_limits = true;
    options.limits = *limits;
  }
  o.report = RunSession(&bench, test::HandTunedGains(), "hand.json", model::PaperTrajectory(),
                        options, &rig->interrupt);
  o.controlled = o.trace.size();
  for (int k = 0; k < 250; ++k) rig->plant.Advance(0.0, 0.004);  // the bench stopped: null
  return o;
}

// Largest |y - y(k0)| from period k0 on.
double TravelFrom(const std::vector<model::State>& trace, std::size_t k0) {
  double travel = 0.0;
  for (std::size_t k = k0; k < trace.size(); ++k)
    travel = std::max(travel, std::abs(trace[k].y_m - trace[k0].y_m));
  return travel;
}

std::size_t TripPeriod(const RunReport& r) {
  return static_cast<std::size_t>(std::llround(r.stop_time_s / 0.004));
}

TEST(Brake, AfterAFrozenPositionTheCarriageStopsShortOfWhereClosedValvesLetItCoast) {
  const auto run = [](bool brake) {
    auto rig = std::make_unique<Rig>();
    rig->plant.freeze_y_after = 300;  // mid-move
    return RunOn(rig.get(), brake);
  };
  const Outcome braked = run(true);
  const Outcome coasting = run(false);
  ASSERT_EQ(braked.report.trip.reason, TripReason::kPositionIgnoresForce);
  ASSERT_EQ(coasting.report.trip.reason, TripReason::kPositionIgnoresForce);
  const std::size_t trip = TripPeriod(braked.report);
  ASSERT_EQ(trip, TripPeriod(coasting.report)) << "the same trip: only the answer differs";
  ASSERT_GT(braked.trace[trip].v_m_s, 0.3) << "the carriage was moving fast when it tripped";

  EXPECT_EQ(braked.report.brake.end, BrakeEnd::kRest) << braked.report.StopMessage();
  EXPECT_LT(braked.report.brake.duration_s, 0.3);
  // On closed valves the carriage rides its air springs: it coasts on, then springs back.
  const double braked_mm = 1e3 * TravelFrom(braked.trace, trip);
  const double coasting_mm = 1e3 * TravelFrom(coasting.trace, trip);
  EXPECT_LT(braked_mm, 0.6 * coasting_mm) << braked_mm << " mm braked, " << coasting_mm
                                          << " mm on closed valves";
  // ... and once braked it stays: 1 s with the valves at null after the stop.
  const model::State at_stop = braked.trace[braked.controlled - 1];
  for (std::size_t k = braked.controlled; k < braked.trace.size(); ++k) {
    EXPECT_LT(std::abs(braked.trace[k].y_m - at_stop.y_m), 1e-3) << "period " << k;
  }
  EXPECT_LT(std::abs(braked.trace.back().v_m_s), 1e-3);
}

TEST(Brake, AVelocityLimitBrakesToRest) {
  Rig rig;
  SafetyLimits limits = DefaultSafetyLimits(test::PaperModel());
  limits.velocity_limit_m_s = 0.3;  // the paper trajectory peaks at 0.6 m/s
  const Outcome o = RunOn(&rig, true, &limits);
  ASSERT_EQ(o.report.trip.reason, TripReason::kVelocityLimit) << o.report.StopMessage();
  EXPECT_EQ(o.report.brake.end, BrakeEnd::kRest) << o.report.StopMessage();
  EXPECT_THAT(o.report.StopMessage(), HasSubstr("; braked "));
  EXPECT_LT(std::abs(o.trace.back().v_m_s), 1e-3);
}

TEST(Brake, AFaultThatLeavesNothingToBrakeOnCutsItShort) {
  Rig rig;
  rig.plant.freeze_y_after = 300;
  rig.plant.nan_after = 312;  // during the braking
  const Outcome o = RunOn(&rig, true);
  ASSERT_EQ(o.report.trip.reason, TripReason::kPositionIgnoresForce);
  EXPECT_EQ(o.report.brake.end, BrakeEnd::kFault);
  EXPECT_EQ(o.report.brake.fault.reason, TripReason::kNonFiniteSensor);
  EXPECT_EQ(o.report.stats.samples, 313u) << "the stop answers the NaN sample itself";
  EXPECT_THAT(o.report.StopMessage(), HasSubstr("cut short by a non-finite sensor value"));
}

TEST(Brake, DisabledTheStopGoesAtOnce) {
  Rig rig;
  rig.plant.freeze_y_after = 300;
  const Outcome o = RunOn(&rig, false);
  EXPECT_EQ(o.report.brake.end, BrakeEnd::kNone);
  EXPECT_EQ(o.report.stats.samples, TripPeriod(o.report) + 1) << "no command after the trip's";
  EXPECT_EQ(o.report.log.u_V.back(), 0.0);
}

TEST(Brake, OnlyTripsThatLeaveVelocityPressuresAndTheLinkSoundBrake) {
  EXPECT_TRUE(BrakesAfter(TripReason::kFrozenPosition));
  EXPECT_TRUE(BrakesAfter(TripReason::kPositionIgnoresForce));
  EXPECT_TRUE(BrakesAfter(TripReason::kPositionLimit));
  EXPECT_TRUE(BrakesAfter(TripReason::kVelocityLimit));
  EXPECT_TRUE(BrakesAfter(TripReason::kLoggerOverrun));
  for (TripReason r : {TripReason::kEndStop, TripReason::kBenchSensorFault,
                       TripReason::kBenchWatchdog, TripReason::kNonFiniteSensor,
                       TripReason::kPressureLow, TripReason::kPressureHigh,
                       TripReason::kFrozenSensors, TripReason::kFrozenPressure,
                       TripReason::kMissingSamples, TripReason::kLinkLoss,
                       TripReason::kLateSamples, TripReason::kBenchClosed, TripReason::kSeqJump,
                       TripReason::kCommandLag}) {
    EXPECT_FALSE(BrakesAfter(r)) << Describe(r);
  }
}

TEST(Brake, BrakingDoesNotAllocate) {
  Rig rig;
  rig.plant.interrupt = &rig.interrupt;
  rig.plant.interrupt_after = 300;
  InProcessBench bench = rig.Bench();
  ControllerOptions options;
  options.limits = DefaultSafetyLimits(test::PaperModel());
  Controller controller(&bench, test::HandTunedGains(), model::PaperTrajectory(), options);
  controller.Prepare();
  controller.Begin(bench.Start(nullptr));
  test::ArmAllocationCounter();
  const StopKind stop = controller.RunLoop(&rig.interrupt);
  const long allocations = test::DisarmAllocationCounter();
  EXPECT_EQ(stop, StopKind::kInterrupted);
  EXPECT_EQ(allocations, 0) << "allocations inside RunLoop";
  EXPECT_EQ(controller.Finish().brake.end, BrakeEnd::kRest);
}

TEST(Brake, OptionsOutOfRangeAreRefused) {
  Rig rig;
  InProcessBench bench = rig.Bench();
  ControllerOptions options;
  options.limits = DefaultSafetyLimits(test::PaperModel());
  options.brake.bandwidth_rad_s = 1000.0;  // 4 rad per sample: no loop
  EXPECT_THROW(Controller(&bench, test::HandTunedGains(), model::PaperTrajectory(), options),
               std::invalid_argument);
  options.brake = {};
  options.brake.max_time_s = std::nan("");
  EXPECT_THROW(Controller(&bench, test::HandTunedGains(), model::PaperTrajectory(), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace pneumo::runtime
