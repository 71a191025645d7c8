#include "pneumo/runtime/in_process_bench.hpp"

#include <cmath>
#include <stdexcept>

#include "pneumo/model/monotonic_clock.hpp"

namespace pneumo::runtime {
namespace {

using model::MonotonicNs;
using model::SleepUntilNs;

}  // namespace

InProcessBench::InProcessBench(model::Plant* plant, const InProcessBenchOptions& options)
    : plant_(plant), options_(options) {
  if (!(options.sample_time_s > 0.0))
    throw std::invalid_argument("InProcessBench: the sample time must be positive");
  if (plant == nullptr) throw std::invalid_argument("InProcessBench: no plant");
  period_ns_ = std::llround(options.sample_time_s * 1e9);
  description_ = options.clock == Clock::kSimulated ? "sim (in-process virtual rig, simulated time)"
                                                    : "sim (in-process virtual rig, real time)";
}

std::int64_t InProcessBench::now_ns() const noexcept {
  if (options_.clock == Clock::kSimulated) return static_cast<std::int64_t>(seq_) * period_ns_;
  return MonotonicNs();
}

BenchSample InProcessBench::Sample() noexcept {
  BenchSample s;
  s.seq = seq_;
  s.measurement = plant_->Measure();
  s.applied_seq = applied_seq_;
  if (samples_without_command_ >= options_.watchdog_samples)
    s.measurement.status |= model::kStatusWatchdog;
  s.arrival_ns = options_.clock == Clock::kSimulated ? static_cast<std::int64_t>(seq_) * period_ns_
                                                     : MonotonicNs();
  ++counters_.received;
  return s;
}

BenchSample InProcessBench::Start(const std::atomic<bool>* interrupt) {
  if (interrupt != nullptr && interrupt->load()) throw StartInterrupted("sim: interrupted before the start");
  plant_->Reset(options_.initial_position_m);
  seq_ = 1;
  u_V_ = 0.0;
  command_seq_ = applied_seq_ = 0;
  has_new_command_ = false;
  samples_without_command_ = 0;
  stopped_ = false;
  start_ns_ = MonotonicNs() - period_ns_;  // so that sample seq is due at start + seq Ts
  return Sample();
}

WaitStatus InProcessBench::Wait(std::int64_t deadline_ns, BenchSample* out) noexcept {
  if (stopped_) return WaitStatus::kClosed;
  if (options_.clock == Clock::kRealTime) {
    const std::int64_t due = start_ns_ + static_cast<std::int64_t>(seq_ + 1) * period_ns_;
    if (due > deadline_ns) {
      SleepUntilNs(deadline_ns);
      return WaitStatus::kTimeout;
    }
  }
  // The watchdog of formats.md, at the bench's sample.
  if (has_new_command_) {
    samples_without_command_ = 0;
  } else if (++samples_without_command_ >= options_.watchdog_samples) {
    u_V_ = 0.0;
    command_seq_ = 0;
  }
  applied_seq_ = command_seq_;
  has_new_command_ = false;
  plant_->Advance(u_V_, options_.sample_time_s);
  ++seq_;
  if (options_.clock == Clock::kRealTime)
    SleepUntilNs(start_ns_ + static_cast<std::int64_t>(seq_) * period_ns_);
  *out = Sample();
  return WaitStatus::kSample;
}

bool InProcessBench::Send(const model::BenchCommand& command) noexcept {
  if (!std::isfinite(command.u_V)) {
    ++counters_.non_finite;
    return true;  // dropped by the bench, as over the link
  }
  if (command.flags & model::kCommandStop) {  // whatever its seq (formats.md)
    u_V_ = 0.0;
    stopped_ = true;
    return true;
  }
  if (command.seq != seq_) {  // answers an older sample: the bench drops it
    ++counters_.old_seq;
    return true;
  }
  u_V_ = command.u_V;
  command_seq_ = command.seq;
  has_new_command_ = true;
  return true;
}

}  // namespace pneumo::runtime
