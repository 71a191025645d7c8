// What the loop does when the link misbehaves (issue "safe on a real bench"), on the scripted
// in-process bench: deterministic, simulated time.
#include <algorithm>
#include <atomic>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/bench_protocol.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/runtime/session.hpp"
#include "runtime/runtime_test_support.hpp"
#include "runtime/scripted_bench.hpp"

namespace pneumo::runtime {
namespace {

using ::testing::HasSubstr;

RunReport RunScripted(test::ScriptedBench* bench, const std::atomic<bool>* interrupt = nullptr) {
  SessionOptions options;
  options.gate.allow_unverified = true;
  return RunSession(bench, test::HandTunedGains(), "hand.json", model::PaperTrajectory(), options,
                    interrupt);
}

// The stop must reach a bench that drops commands with an old seq: newer than every command
// sent before it, and repeated.
void ExpectFreshRepeatedStop(const test::ScriptedBench& bench) {
  const auto stops = bench.stops();
  ASSERT_EQ(stops.size(), static_cast<std::size_t>(kStopRepeats));
  for (const auto& s : stops) {
    EXPECT_EQ(s.seq, stops.front().seq);
    EXPECT_EQ(s.u_V, 0.0);
  }
  EXPECT_TRUE(model::SeqNewer(stops.front().seq, bench.newest_before_stop()))
      << "stop seq " << stops.front().seq << " was already answered ("
      << bench.newest_before_stop() << ")";
}

// formats.md's clock: the period is the bench's (within a few percent of the gains'), and a
// sample is late against the arrivals before it, never against one early sample.
TEST(LinkSafety, ABenchOnePercentSlowerThanTheGainsRunsToTheEndWithNoLateSample) {
  test::ScriptedBench bench(-0.125, 0.00404);
  const RunReport r = RunScripted(&bench);
  EXPECT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.late, 0u);
}

TEST(LinkSafety, AControllerClockDriftingFromTheBenchsMakesNoSampleLate) {
  test::ScriptedBench bench;
  bench.clock_scale = 1.001;  // 1000 ppm: 4 us a sample, 2 ms (the tolerance) in 500 samples
  const RunReport r = RunScripted(&bench);
  EXPECT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.late, 0u);
}

TEST(LinkSafety, OneEarlySampleDoesNotMakeTheOthersLate) {
  test::ScriptedBench bench;
  bench.early_at = 100;
  bench.early_ns = 2'500'000;  // more than the 2 ms tolerance
  const RunReport r = RunScripted(&bench);
  EXPECT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.late, 0u);
}

// A late sample is still caught: one arriving 3 ms (0.75 Ts) after its time, alone.
TEST(LinkSafety, SamplesLateAgainstTheArrivalsBeforeThemAreCounted) {
  test::ScriptedBench bench;
  bench.early_at = 400;
  bench.early_ns = -3'000'000;
  const RunReport r = RunScripted(&bench);
  EXPECT_EQ(r.stats.late, 1u) << "the one late sample, and none after it";
}

// A burst that takes every copy of the stop: the bench runs on (its watchdog nulls the valves
// after 3 samples), and each measurement it sends after the stop is answered by another stop.
TEST(LinkSafety, AStopLostInABurstIsSentAgainWhileTheBenchRunsOn) {
  test::ScriptedBench bench;
  bench.drop_stops = kStopRepeats + 2;  // the first stop's copies, and two of the second's
  const RunReport r = RunScripted(&bench);
  EXPECT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.stop_resends, 1u) << "one measurement came after the lost stop";
  EXPECT_EQ(bench.stops().size(), 2u * kStopRepeats);
  BenchSample s;
  EXPECT_EQ(bench.Wait(0, &s), WaitStatus::kClosed) << "the bench got the second stop";
}

// The bench that did not get the stop goes on sending, here non-finite values only: each is
// answered by another stop all the same.
TEST(LinkSafety, AStopLostInABurstIsSentAgainWhenTheBenchSendsOnlyNonFiniteValues) {
  test::ScriptedBench bench;
  bench.drop_stops = kStopRepeats;
  bench.nan_after_stop = true;
  const RunReport r = RunScripted(&bench);
  EXPECT_EQ(r.stats.stop_resends, 1u);
  ASSERT_EQ(bench.stops().size(), 2u * kStopRepeats);
  EXPECT_TRUE(model::SeqNewer(bench.stops().back().seq, bench.stops().front().seq));
  BenchSample s;
  EXPECT_EQ(bench.Wait(0, &s), WaitStatus::kClosed) << "the bench got the second stop";
}

// A delay that persists (3 ms, more than the 2 ms tolerance) trips before the arrivals' median
// takes it in: 25 late samples in a row.
TEST(LinkSafety, ASustainedDelayTripsOnLateSamples) {
  test::ScriptedBench bench;
  bench.delay_from = 400;
  bench.delay_ns = 3'000'000;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kTripped) << r.StopMessage();
  EXPECT_EQ(r.trip.reason, TripReason::kLateSamples);
  EXPECT_EQ(r.stats.late, 25u);
}

TEST(LinkSafety, ALateRunLongerThanHalfTheArrivalWindowIsRefused) {
  test::ScriptedBench bench;
  SessionOptions options;
  options.gate.allow_unverified = true;
  options.use_custom_limits = true;
  options.limits = DefaultSafetyLimits(test::HandTunedGains().model);
  options.limits.max_consecutive_late = 32;
  EXPECT_THROW((void)RunSession(&bench, test::HandTunedGains(), "hand.json",
                                model::PaperTrajectory(), options, nullptr),
               std::invalid_argument);
  EXPECT_EQ(bench.starts, 0) << "refused before the bench started";
}

TEST(LinkSafety, AStopThatArrivesIsNotSentAgain) {
  test::ScriptedBench bench;
  const RunReport r = RunScripted(&bench);
  EXPECT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.stop_resends, 0u);
  EXPECT_EQ(bench.stops().size(), static_cast<std::size_t>(kStopRepeats));
}

TEST(LinkSafety, AStopAfterTimeoutsCarriesAFreshSeq) {
  test::ScriptedBench bench;
  bench.silent_from = 300;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kTripped);
  EXPECT_EQ(r.trip.reason, TripReason::kMissingSamples);
  EXPECT_THAT(r.StopMessage(), HasSubstr("measurements missing several samples in a row (3 in a row)"));
  EXPECT_EQ(r.log.size(), 300u) << "every sample before the bench went silent";
  ExpectFreshRepeatedStop(bench);
  BenchSample s;
  EXPECT_EQ(bench.Wait(0, &s), WaitStatus::kTimeout);  // still silent, as scripted
}

TEST(LinkSafety, AStopAfterANonFiniteDatagramCarriesAFreshSeq) {
  test::ScriptedBench bench;
  bench.bad_sensor_at = 300;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kTripped);
  EXPECT_EQ(r.trip.reason, TripReason::kNonFiniteSensor);
  ExpectFreshRepeatedStop(bench);
  BenchSample s;
  EXPECT_EQ(bench.Wait(0, &s), WaitStatus::kClosed) << "the bench honoured the stop";
}

TEST(LinkSafety, AStopAfterCtrlCCarriesAFreshSeq) {
  test::ScriptedBench bench;
  std::atomic<bool> interrupt{false};
  bench.interrupt = &interrupt;
  bench.interrupt_at = 300;
  const RunReport r = RunScripted(&bench, &interrupt);
  ASSERT_EQ(r.stop, StopKind::kInterrupted);
  ExpectFreshRepeatedStop(bench);
}

// The tracking metrics are the trajectory's, up to the stop: the braking after Ctrl-C holds
// another reference (the position at the stop), and its samples are logged but not counted.
TEST(LinkSafety, TrackingAfterCtrlCCountsTheSamplesUpToTheStopOnly) {
  test::ScriptedBench bench;
  std::atomic<bool> interrupt{false};
  bench.interrupt = &interrupt;
  bench.interrupt_at = 300;
  const RunReport r = RunScripted(&bench, &interrupt);
  ASSERT_EQ(r.stop, StopKind::kInterrupted);
  ASSERT_NE(r.brake.end, BrakeEnd::kNone);
  double max_error = 0.0;
  std::size_t tracked = 0;
  for (std::size_t k = 0; k < r.log.size(); ++k) {
    if (r.log.t_s[k] > r.stop_time_s + 1e-9) continue;
    ++tracked;
    max_error = std::max(max_error, std::abs(r.log.y_m[k] - r.log.y_ref_m[k]));
  }
  EXPECT_LT(tracked, r.log.size()) << "the braking samples are in the log";
  EXPECT_DOUBLE_EQ(r.metrics.max_error_m, max_error);
}

// formats.md: a log's mass_kg is the mass the operator put on the carriage (identify's prior),
// not the gains' nominal one, unless nobody said; then the log says so.
TEST(RunLog, CarriesTheCarriagesMassWhenToldAndSaysSoWhenNot) {
  const auto mass_source = [](const model::RigLog& log) {
    for (const auto& [k, v] : log.metadata)
      if (k == "mass_source") return v;
    return std::string();
  };
  {
    test::ScriptedBench bench;
    const RunReport r = RunScripted(&bench);
    ASSERT_TRUE(r.log.mass_kg);
    EXPECT_EQ(*r.log.mass_kg, test::HandTunedGains().model.mechanics.mass_kg);
    EXPECT_THAT(mass_source(r.log), HasSubstr("not told the carriage's (--mass-kg)"));
  }
  {
    test::ScriptedBench bench;
    SessionOptions options;
    options.gate.allow_unverified = true;
    options.controller.carriage_mass_kg = 17.0;
    const RunReport r = RunSession(&bench, test::HandTunedGains(), "hand.json",
                                   model::PaperTrajectory(), options, nullptr);
    ASSERT_TRUE(r.log.mass_kg);
    EXPECT_EQ(*r.log.mass_kg, 17.0);
    EXPECT_EQ(mass_source(r.log), "");
  }
}

TEST(LinkSafety, TheLastCommandIsARepeatedStop) {
  test::ScriptedBench bench;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  ExpectFreshRepeatedStop(bench);
}

TEST(LinkSafety, AnEndStopReportedByALateMeasurementStopsTheRun) {
  test::ScriptedBench bench;
  bench.late_status_at = 500;
  bench.late_status = model::kStatusEndStop;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kTripped) << r.StopMessage();
  EXPECT_EQ(r.trip.reason, TripReason::kEndStop);
  EXPECT_EQ(r.stats.samples, 501u) << "tripped at the sample that came with it";
  ExpectFreshRepeatedStop(bench);
}

TEST(LinkSafety, ALateEndStopCountsEvenWhenNoSampleComesWithIt) {
  test::ScriptedBench bench;
  bench.late_status_at = 500;
  bench.late_status = model::kStatusEndStop;
  bench.silent_from = 500;  // the late datagram is all that comes
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kTripped) << r.StopMessage();
  EXPECT_EQ(r.trip.reason, TripReason::kEndStop) << r.StopMessage();
}

TEST(LinkSafety, ASeqJumpStopsSayingSoWithoutUsingTheSample) {
  test::ScriptedBench bench;
  bench.seq_jump_at = 300;  // the 300th Wait returns seq 301 + 100000
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kTripped);
  EXPECT_EQ(r.trip.reason, TripReason::kSeqJump);
  EXPECT_THAT(r.StopMessage(),
              HasSubstr("safety stop at t = 1.196 s: the measurement seq jumped from 300 to 100301"));
  EXPECT_EQ(r.stats.missed, 0u) << "the jump is not counted as lost samples";
  EXPECT_EQ(r.stats.samples, 300u);
  EXPECT_EQ(r.log.size(), 300u);
  const auto stops = bench.stops();
  ASSERT_FALSE(stops.empty());
  EXPECT_EQ(stops.front().seq, 100301u) << "the stop answers the bench's own seq";
}

TEST(LinkSafety, AWrapOfSeqPastZeroIsOneSample) {
  test::ScriptedBench bench;
  bench.first_seq = 0xffffffffu - 500;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.samples, 1141u);
  EXPECT_EQ(r.stats.missed, 0u);
  EXPECT_NEAR(r.log.t_s.back(), 4.56, 1e-9);
}

TEST(CommandLag, IsReportedAndLoggedPerSample) {
  test::ScriptedBench bench;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.lag_known, r.stats.samples - 1) << "all but the first sample";
  EXPECT_EQ(r.stats.CommandLagText(), "p50 0, max 0 samples");
  ASSERT_EQ(r.log.extra_columns.size(), 2u);
  EXPECT_EQ(r.log.extra_columns[0].first, "command_lag[samples]");
  ASSERT_EQ(r.log.extra_columns[0].second.size(), r.log.size());
  EXPECT_EQ(r.log.extra_columns[0].second.front(), -1.0) << "the first sample: nothing applied";
  EXPECT_EQ(r.log.extra_columns[0].second.back(), 0.0);
  EXPECT_EQ(r.log.extra_columns[1].first, "latency[us]");
}

TEST(CommandLag, AConstantLagWithinTheBudgetIsReported) {
  test::ScriptedBench bench;
  bench.extra_lag = 1;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.CommandLagText(), "p50 1, max 1 samples");
}

TEST(CommandLag, BeyondTheBudgetStops) {
  test::ScriptedBench bench;
  bench.extra_lag = 3;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kTripped);
  EXPECT_EQ(r.trip.reason, TripReason::kCommandLag);
  EXPECT_THAT(r.StopMessage(), HasSubstr("commands take effect too late"));
  EXPECT_THAT(r.StopMessage(), HasSubstr("(3 samples)"));
  ExpectFreshRepeatedStop(bench);
}

// Measurement n can only report a command answering n - 1 or older: applied_seq n is a bench
// fault, said as such, not "the bench leaves applied_seq 0".
TEST(CommandLag, AnAppliedSeqNotOlderThanTheMeasurementIsABenchFault) {
  test::ScriptedBench bench;
  bench.applied_is_own_seq = true;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.lag_known, 0u);
  EXPECT_EQ(r.stats.lag_impossible, r.stats.samples);
  EXPECT_EQ(r.stats.CommandLagText(),
            "unknown; bench fault: " + std::to_string(r.stats.samples) +
                " samples report applied_seq >= their own seq");
}

TEST(CommandLag, IsUnknownWhenTheBenchLeavesAppliedSeqZero) {
  test::ScriptedBench bench;
  bench.reports_applied = false;
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(r.stats.lag_known, 0u);
  EXPECT_EQ(r.stats.CommandLagText(), "unknown (the bench leaves applied_seq 0)");
}

TEST(SessionStart, TheLoggerRunsBeforeTheBenchIsStarted) {
  test::ScriptedBench bench;
  const long threads_before = test::ScriptedBench::ThreadCount();
  const RunReport r = RunScripted(&bench);
  ASSERT_EQ(r.stop, StopKind::kCompleted) << r.StopMessage();
  EXPECT_EQ(bench.starts, 1);
  // At least one more: ThreadSanitizer starts its own background thread with the first thread.
  EXPECT_GE(bench.threads_at_start, threads_before + 1) << "the logger thread was not running";
}

TEST(SessionStart, RefusedGainsNeverStartTheBench) {
  test::ScriptedBench bench;
  SessionOptions options;  // no --allow-unverified: hand-tuned gains are refused
  EXPECT_THROW((void)RunSession(&bench, test::HandTunedGains(), "hand.json",
                                model::PaperTrajectory(), options, nullptr),
               model::FormatError);
  EXPECT_EQ(bench.starts, 0) << "no hello before the refusal";
  EXPECT_TRUE(bench.sent.empty());
}

TEST(LinkSafety, TheInProcessBenchHonoursAStopWhateverItsSeq) {
  rig::VirtualRig rig(rig::DefaultRigParams(), {.seed = 1});
  InProcessBench bench(&rig, {.sample_time_s = 0.004});
  const BenchSample first = bench.Start(nullptr);
  BenchSample s;
  ASSERT_EQ(bench.Wait(0, &s), WaitStatus::kSample);
  ASSERT_TRUE(bench.Send({.seq = first.seq, .u_V = 0.0, .flags = model::kCommandStop}));
  EXPECT_EQ(bench.Wait(0, &s), WaitStatus::kClosed);
}

}  // namespace
}  // namespace pneumo::runtime
