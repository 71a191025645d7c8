// The one narrow interface between the controller and a bench. The bench is the clock master:
// it produces one measurement per sample period, and the controller answers each with one
// command. A new backend (a DAQ card, a fieldbus) is one new class implementing this.
//
// Start() runs before the loop and may block, allocate and throw. Everything else runs inside
// the loop: no allocation, no exception, no blocking lock, and no wait past the given deadline.
#pragma once

#include <atomic>
#include <cstdint>
#include <stdexcept>

#include "pneumo/model/bench_protocol.hpp"
#include "pneumo/model/measurement.hpp"

namespace pneumo::runtime {

// Start() gave up because the run was interrupted (Ctrl-C) before the loop began.
struct StartInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct BenchSample {
  std::uint32_t seq{};
  model::Measurement measurement;
  std::int64_t arrival_ns{};  // on the bench's clock (now_ns())
  std::uint32_t applied_seq{};  // formats.md: the command applied over the period; 0 unknown
};

enum class WaitStatus {
  kSample,      // *out holds a sample newer than any returned before
  kTimeout,     // nothing valid before the deadline
  kBadSensor,   // the bench sent a sample with non-finite values (the codec dropped it)
  kClosed,      // the bench is gone or has stopped
};

// What the link dropped or could not send (formats.md: "either side drops ... and counts it").
struct BenchCounters {
  std::uint64_t received{};     // valid samples returned
  std::uint64_t wrong_size{};
  std::uint64_t wrong_magic{};
  std::uint64_t non_finite{};
  std::uint64_t old_seq{};      // older than one already returned, or overtaken while queued
  std::uint64_t send_failed{};
  std::uint64_t other_sender{};  // datagrams from another host than the bench's (not counted in dropped())
  std::uint64_t dropped() const { return wrong_size + wrong_magic + non_finite + old_seq; }
};

class Bench {
 public:
  virtual ~Bench() = default;

  // Connects (or resets) the bench and returns its first sample, not yet answered: the loop
  // answers it first. Afterwards sample_time_s() is the bench's period. Throws
  // std::runtime_error naming the bench when it does not answer, and StartInterrupted when
  // *interrupt (may be null) is set meanwhile; either way a bench that has begun is stopped.
  virtual BenchSample Start(const std::atomic<bool>* interrupt) = 0;
  virtual double sample_time_s() const = 0;

  // Waits until the next sample or the deadline (on now_ns()'s clock), whichever comes first.
  [[nodiscard]] virtual WaitStatus Wait(std::int64_t deadline_ns, BenchSample* out) noexcept = 0;
  // Sends one command; false when it could not be sent (counted in send_failed).
  [[nodiscard]] virtual bool Send(const model::BenchCommand& command) noexcept = 0;
  // The status bits of the measurements dropped as old (late, or overtaken) since the last call,
  // then cleared: formats.md counts them, so an end stop reported late still stops the run.
  virtual std::uint32_t TakeLateStatus() noexcept { return 0; }

  // The clock the deadlines and arrival times are on: CLOCK_MONOTONIC for a real-time bench,
  // the simulated time for a simulated one.
  virtual std::int64_t now_ns() const noexcept = 0;
  virtual BenchCounters counters() const noexcept = 0;
  // "udp://127.0.0.1:5555", "sim" ... for messages and the log.
  virtual const char* description() const noexcept = 0;
};

// A stop is sent this many times: a bench honours it whatever its seq (formats.md), so the
// repeats are harmless, and one lost datagram no longer leaves the valves to the watchdog.
inline constexpr int kStopRepeats = 3;

// Valves to null and the bench stopped. `seq` should be newer than every command sent before, so
// that a bench that drops old commands even for a stop still honours it.
inline void SendStop(Bench* bench, std::uint32_t seq) noexcept {
  for (int i = 0; i < kStopRepeats; ++i)
    (void)bench->Send({.seq = seq, .u_V = 0.0, .flags = model::kCommandStop});
}

}  // namespace pneumo::runtime
