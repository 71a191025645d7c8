// What RequestRealtime reports is what the kernel then says of the thread: each request is
// checked against sched_getscheduler / sched_getaffinity, granted or not on this host.
#include "pneumo/runtime/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <stdexcept>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/monotonic_clock.hpp"

namespace pneumo::runtime {
namespace {

using ::testing::HasSubstr;

// Runs `f` on a fresh thread, so that the test process keeps its own scheduling.
template <typename F>
void OnThread(F f) {
  std::thread t(f);
  t.join();
}

TEST(Realtime, NothingAskedNothingChanged) {
  OnThread([] {
    const RealtimeGrant g = RequestRealtime({});
    EXPECT_FALSE(g.fifo);
    EXPECT_FALSE(g.memory_locked);
    EXPECT_FALSE(g.pinned);
    EXPECT_EQ(g.text, "normal scheduling (not asked)");
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  });
}

TEST(Realtime, FifoIsReportedAsTheKernelHasIt) {
  OnThread([] {
    const RealtimeGrant g = RequestRealtime({.fifo_priority = 10});
    int policy = -1;
    sched_param param{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
    EXPECT_EQ(g.fifo, policy == SCHED_FIFO) << g.text;
    if (g.fifo) {
      EXPECT_EQ(param.sched_priority, 10);
      EXPECT_EQ(g.text, "SCHED_FIFO 10 granted");
    } else {
      EXPECT_THAT(g.text, HasSubstr("SCHED_FIFO 10 refused ("));
      EXPECT_THAT(g.text, HasSubstr("needs CAP_SYS_NICE"));
    }
  });
}

TEST(Realtime, PinningToCpuZeroLeavesOnlyIt) {
  OnThread([] {
    const RealtimeGrant g = RequestRealtime({.cpu = 0});
    cpu_set_t set;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof set, &set), 0);
    EXPECT_EQ(g.pinned, CPU_COUNT(&set) == 1 && CPU_ISSET(0, &set)) << g.text;
    if (g.pinned) {
      EXPECT_THAT(g.text, HasSubstr("pinned to CPU 0"));
    }
  });
}

TEST(Realtime, LockingMemoryIsReportedEitherWay) {
  const RealtimeGrant g = RequestRealtime({.lock_memory = true});
  EXPECT_THAT(g.text, HasSubstr(g.memory_locked ? "memory locked" : "memory lock refused ("));
  if (g.memory_locked) munlockall();
}

TEST(Realtime, ImpossibleRequestsAreRefusedBeforeAnything) {
  EXPECT_THROW(RequestRealtime({.fifo_priority = 100}), std::invalid_argument);
  EXPECT_THROW(RequestRealtime({.fifo_priority = -1}), std::invalid_argument);
  EXPECT_THROW(RequestRealtime({.cpu = static_cast<int>(sysconf(_SC_NPROCESSORS_CONF))}),
               std::invalid_argument);
  EXPECT_THROW(RequestRealtime({.cpu = -2}), std::invalid_argument);
}

// The old sleeps spun on EINVAL (a negative deadline) and drifted (relative sleeps).
TEST(MonotonicClock, SleepingUntilThePastOrANegativeTimeReturns) {
  model::SleepUntilNs(-5);
  model::SleepUntilNs(0);
  model::SleepUntilNs(model::MonotonicNs() - 1'000'000);
  SUCCEED() << "returned (a spin would hang the test until its ctest timeout)";
}

TEST(MonotonicClock, SleepEndsAtOrAfterItsAbsoluteDeadline) {
  const std::int64_t deadline = model::MonotonicNs() + 2'000'000;
  model::SleepUntilNs(deadline);
  EXPECT_GE(model::MonotonicNs(), deadline);  // never early; how late is the host's business
}

TEST(MonotonicClock, WaitingOnASilentSocketEndsAtTheDeadline) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const std::int64_t deadline = model::MonotonicNs() + 2'000'000;
  EXPECT_EQ(model::WaitReadableUntilNs(fds[0], deadline), model::WaitResult::kDeadline);
  EXPECT_GE(model::MonotonicNs(), deadline);
  ASSERT_EQ(write(fds[1], "x", 1), 1);
  EXPECT_EQ(model::WaitReadableUntilNs(fds[0], model::MonotonicNs() + 1'000'000'000),
            model::WaitResult::kReadable);
  EXPECT_EQ(model::WaitReadableUntilNs(fds[0], -1), model::WaitResult::kReadable)
      << "data already there: readable even past the deadline";
  close(fds[0]);
  close(fds[1]);
  EXPECT_EQ(model::WaitReadableUntilNs(fds[0], model::MonotonicNs() + 1'000'000),
            model::WaitResult::kError) << "a closed descriptor";
}

}  // namespace
}  // namespace pneumo::runtime
