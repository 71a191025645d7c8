// The loop on the in-process virtual rig: tracking, the log, faults, and no allocation.
#include "pneumo/runtime/controller.hpp"

#include <atomic>
#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/errors.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/runtime/in_process_bench.hpp"
#include "pneumo/runtime/session.hpp"
#include "runtime/counting_new.hpp"
#include "runtime/faulty_plant.hpp"
#include "runtime/runtime_test_support.hpp"

namespace pneumo::runtime {
namespace {

using ::testing::HasSubstr;

RunReport RunHandTuned(Rig* rig, double initial_position_m = -0.125) {
  InProcessBench bench = rig->Bench(initial_position_m);
  SessionOptions options;
  options.gate.allow_unverified = true;
  return RunSession(&bench, test::HandTunedGains(), "hand.json", model::PaperTrajectory(),
                    options, &rig->interrupt);
}

TEST(Controller, TracksThePaperTrajectoryOnTheVirtualRig) {
  Rig rig;
  const RunReport r = RunHandTuned(&rig);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.samples, 1141u);  // 4.5625 s at 4 ms, both ends
  EXPECT_EQ(r.stats.missed, 0u);
  EXPECT_LT(r.metrics.max_error_m, 2.5e-3);
  EXPECT_LT(r.metrics.steady_state_error_m, 100e-6);
  EXPECT_EQ(r.log.u_V.back(), 0.0) << "the last command puts the valves to null";
}

TEST(Controller, TheLogRoundTripsThroughTheReaderWithItsMetadata) {
  Rig rig;
  const RunReport r = RunHandTuned(&rig);
  const auto path = (test::TestDir() / "run.csv").string();
  model::WriteLog(path, r.log);
  const model::RigLog back = model::ReadLog(path);
  EXPECT_EQ(back.size(), 1141u);
  EXPECT_EQ(back.y_ref_m.size(), back.size());
  EXPECT_EQ(back.v_m_s.size(), back.size());
  EXPECT_EQ(*back.mass_kg, 32.0);  // the gains' model
  EXPECT_EQ(*back.sample_time_s, 0.004);
  EXPECT_EQ(*back.supply_pressure_Pa, 7e5);
  EXPECT_EQ(*back.temperature_K, 293.0);
  bool unverified = false, stop = false;
  for (const auto& [key, value] : back.metadata) {
    unverified |= key == "unverified" && value == "true";
    stop |= key == "stop" && value.rfind("completed", 0) == 0;
  }
  EXPECT_TRUE(unverified);
  EXPECT_TRUE(stop);
  for (std::size_t k = 0; k < back.size(); ++k) EXPECT_NEAR(back.t_s[k], 0.004 * static_cast<double>(k), 1e-12);
}

TEST(Controller, TheLoopDoesNotAllocate) {
  Rig rig;
  InProcessBench bench = rig.Bench();
  ControllerOptions options;
  options.limits = DefaultSafetyLimits(test::PaperModel());
  Controller controller(&bench, test::HandTunedGains(), model::PaperTrajectory(), options);
  controller.Prepare();
  controller.Begin(bench.Start(nullptr));
  test::ArmAllocationCounter();
  const StopKind stop = controller.RunLoop(nullptr);
  const long allocations = test::DisarmAllocationCounter();
  EXPECT_EQ(stop, StopKind::kCompleted);
  EXPECT_EQ(allocations, 0) << "allocations inside RunLoop";
  EXPECT_EQ(controller.Finish().log.size(), 1141u);
}

TEST(Controller, ApproachesTheTrajectoryStartFromWhereTheCarriageIs) {
  Rig rig;
  const RunReport r = RunHandTuned(&rig, /*initial_position_m=*/0.0);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_NEAR(r.log.y_ref_m.front(), 0.0, 1e-4);
  EXPECT_GT(r.stats.samples, 1141u);
  EXPECT_NEAR(r.log.y_ref_m.back(), -0.125, 1e-9);
  EXPECT_LT(r.metrics.max_error_m, 2.5e-3);
}

TEST(Controller, ANonFiniteSensorStopsAtThatSampleWithTheLogIntactUpToIt) {
  Rig rig;
  rig.plant.nan_after = 600;
  const RunReport r = RunHandTuned(&rig);
  ASSERT_EQ(r.stop, StopKind::kTripped);
  EXPECT_EQ(r.trip.reason, TripReason::kNonFiniteSensor);
  EXPECT_EQ(r.log.size(), 600u) << "every sample before the bad one";
  EXPECT_EQ(r.stats.samples, 601u);
  EXPECT_THAT(r.StopMessage(), HasSubstr("safety stop at t = 2.400 s: a non-finite sensor value"));
  const auto path = (test::TestDir() / "run.csv").string();
  model::WriteLog(path, r.log);
  EXPECT_EQ(model::ReadLog(path).size(), 600u);
}

TEST(Controller, AFrozenSensorStopsWithinThreeSamples) {
  Rig rig;
  rig.plant.freeze_after = 500;  // samples 500, 501, ... repeat sample 499
  const RunReport r = RunHandTuned(&rig);
  ASSERT_EQ(r.stop, StopKind::kTripped);
  EXPECT_EQ(r.trip.reason, TripReason::kFrozenSensors);
  EXPECT_EQ(r.brake.end, BrakeEnd::kNone) << "nothing left to brake on: the stop at once";
  EXPECT_EQ(r.stats.samples, 502u) << "tripped at the 2nd frozen sample (3 identical)";
  EXPECT_EQ(r.log.size(), 502u);
  EXPECT_EQ(r.log.u_V.back(), 0.0);
}

// Only the position sensor sticks, mid-move: the law pushes harder and harder, and the pressures'
// force says the carriage must have moved long before 25 repeated samples.
TEST(Controller, AFrozenPositionSensorIsSeenFromThePressuresWithinAFewSamples) {
  Rig rig;
  rig.plant.freeze_y_after = 300;  // t = 1.2 s, in the first move
  const RunReport r = RunHandTuned(&rig);
  ASSERT_EQ(r.stop, StopKind::kTripped);
  EXPECT_EQ(r.trip.reason, TripReason::kPositionIgnoresForce) << r.StopMessage();
  EXPECT_LE(r.stop_time_s, (300 + 10) * 0.004 + 1e-9) << r.StopMessage();
  EXPECT_THAT(r.StopMessage(), HasSubstr("y repeats while the chamber pressures must move"));
  EXPECT_EQ(r.brake.end, BrakeEnd::kRest) << "v and the pressures are sound: it brakes";
}

TEST(Controller, CtrlCBrakesToRestAndKeepsEverySampleUpToIt) {
  Rig rig;
  rig.plant.interrupt = &rig.interrupt;
  rig.plant.interrupt_after = 300;
  const RunReport r = RunHandTuned(&rig);
  EXPECT_EQ(r.stop, StopKind::kInterrupted);
  EXPECT_EQ(r.brake.end, BrakeEnd::kRest) << r.StopMessage();
  EXPECT_EQ(r.log.size(), 301u + r.brake.samples + 1) << "the trajectory's, the brake's, the stop's";
  EXPECT_THAT(r.StopMessage(), HasSubstr("interrupted at t = 1.200 s; braked "));
  EXPECT_EQ(r.log.u_V.back(), 0.0);
}

TEST(Controller, RefusesGainsForAnotherSampleTimeBeforeTheLoop) {
  Rig rig;
  InProcessBench bench(&rig.plant, {.sample_time_s = 0.005});
  SessionOptions options;
  options.gate.allow_unverified = true;
  try {
    (void)RunSession(&bench, test::HandTunedGains(), "hand.json", model::PaperTrajectory(),
                     options, nullptr);
    FAIL() << "accepted";
  } catch (const model::FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("hand.json: /controller/sample_time_s"));
  }
  BenchSample s;
  EXPECT_EQ(bench.Wait(0, &s), WaitStatus::kClosed) << "the bench got the stop flag";
}

}  // namespace
}  // namespace pneumo::runtime
