#include "pneumo/model/monotonic_clock.hpp"

#include <poll.h>
#include <time.h>

#include <cerrno>

namespace pneumo::model {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

timespec ToTimespec(std::int64_t ns) noexcept {
  return {static_cast<time_t>(ns / kNsPerS), static_cast<long>(ns % kNsPerS)};
}

}  // namespace

std::int64_t MonotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void SleepUntilNs(std::int64_t deadline_ns) noexcept {
  if (deadline_ns <= 0) return;  // in the past; and a negative tv_nsec would be EINVAL
  const timespec ts = ToTimespec(deadline_ns);
  // clock_nanosleep returns the error itself: only EINTR is worth another try.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

WaitResult WaitReadableUntilNs(int fd, std::int64_t deadline_ns) noexcept {
  for (;;) {
    const std::int64_t left_ns = deadline_ns - MonotonicNs();
    const timespec timeout = ToTimespec(left_ns > 0 ? left_ns : 0);
    pollfd p{fd, POLLIN, 0};
    const int r = ppoll(&p, 1, &timeout, nullptr);
    if (r > 0) return (p.revents & (POLLERR | POLLNVAL)) ? WaitResult::kError : WaitResult::kReadable;
    if (r == 0) return WaitResult::kDeadline;
    if (errno != EINTR) return WaitResult::kError;
  }
}

}  // namespace pneumo::model
