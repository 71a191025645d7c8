// The one clock and the one wait of the real-time loops (the runtime, its benches, the rig's
// bench server): CLOCK_MONOTONIC in nanoseconds, and waits to an absolute deadline on it, so
// that periods never drift by the time spent between two waits.
#pragma once

#include <cstdint>

namespace pneumo::model {

std::int64_t MonotonicNs() noexcept;

// Sleeps until `deadline_ns` (clock_nanosleep, TIMER_ABSTIME). Resumes after a signal; returns
// at once for a deadline in the past (negative ones included).
void SleepUntilNs(std::int64_t deadline_ns) noexcept;

enum class WaitResult { kReadable, kDeadline, kError };

// Waits until `fd` has data to read or `deadline_ns`, whichever comes first (ppoll). Resumes
// after a signal, re-aiming at the same deadline.
WaitResult WaitReadableUntilNs(int fd, std::int64_t deadline_ns) noexcept;

}  // namespace pneumo::model
