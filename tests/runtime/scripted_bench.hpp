// A bench for the controller's tests: the in-process virtual rig (simulated time) with faults a
// link can show, injected at a given answered-sample count, and every command the controller
// sent recorded. Deterministic: no socket, no clock.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "pneumo/model/bench_protocol.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/runtime/in_process_bench.hpp"

namespace pneumo::test {

class ScriptedBench final : public runtime::Bench {
 public:
  // From the `n`th Wait() on (counting from 1): -1 never.
  long silent_from = -1;       // the bench stops sending (every Wait times out)
  long bad_sensor_at = -1;     // one datagram dropped for a non-finite value
  long seq_jump_at = -1;       // the bench's seq jumps by seq_jump from there on
  std::uint32_t seq_jump = 100000;
  long late_status_at = -1;    // a datagram with these status bits came late (after its successor)
  std::uint32_t late_status = 0;
  std::uint32_t first_seq = 1;  // the in-process rig's seq 1 is sent as this (to test the wrap)
  long interrupt_at = -1;       // sets *interrupt at that Wait()
  bool reports_applied = true;  // false: applied_seq left 0, as an older bench does
  bool applied_is_own_seq = false;  // a faulty bench: applied_seq = the measurement's own seq
  std::uint32_t extra_lag = 0;  // applied_seq reported this many samples behind the truth
  std::atomic<bool>* interrupt = nullptr;
  long early_at = -1;           // the sample of that Wait() arrives early_ns before its time
  std::int64_t early_ns = 0;
  double clock_scale = 1.0;     // the controller's clock runs this much faster than the bench's
  int drop_stops = 0;           // this many stop commands are lost (a burst), the rest arrive
  bool nan_after_stop = false;  // from the first stop sent on, every datagram is non-finite
  long delay_from = -1;         // from that Wait() on, every sample arrives delay_ns late
  std::int64_t delay_ns = 0;

  explicit ScriptedBench(double initial_position_m = -0.125, double sample_time_s = 0.004)
      : rig_(rig::DefaultRigParams(), {.seed = 5}),
        inner_(&rig_, {.sample_time_s = sample_time_s, .initial_position_m = initial_position_m}) {}

  std::vector<model::BenchCommand> sent;  // reserved: Send() must not allocate in the loop

  int starts = 0;
  long threads_at_start = -1;  // of this process, when Start() was called

  runtime::BenchSample Start(const std::atomic<bool>* start_interrupt) override {
    ++starts;
    threads_at_start = ThreadCount();
    sent.reserve(1 << 16);
    return Outward(inner_.Start(start_interrupt));
  }
  double sample_time_s() const override { return inner_.sample_time_s(); }
  [[nodiscard]] runtime::WaitStatus Wait(std::int64_t deadline_ns,
                                         runtime::BenchSample* out) noexcept override {
    ++waits_;
    if (interrupt != nullptr && waits_ == interrupt_at) interrupt->store(true);
    if (waits_ == late_status_at) pending_status_ |= late_status;
    if (silent_from >= 0 && waits_ >= silent_from) return runtime::WaitStatus::kTimeout;
    if (waits_ == bad_sensor_at) return runtime::WaitStatus::kBadSensor;
    const runtime::WaitStatus w = inner_.Wait(deadline_ns, out);
    if (w == runtime::WaitStatus::kSample) *out = Outward(*out);
    if (w == runtime::WaitStatus::kSample && waits_ == early_at) out->arrival_ns -= early_ns;
    if (w == runtime::WaitStatus::kSample && delay_from >= 0 && waits_ >= delay_from)
      out->arrival_ns += delay_ns;
    if (w == runtime::WaitStatus::kSample && nan_after_stop && stop_seen_)
      return runtime::WaitStatus::kBadSensor;
    return w;
  }
  [[nodiscard]] bool Send(const model::BenchCommand& command) noexcept override {
    if (sent.size() < sent.capacity()) sent.push_back(command);
    stop_seen_ = stop_seen_ || (command.flags & model::kCommandStop) != 0;
    if ((command.flags & model::kCommandStop) && drop_stops > 0) {
      --drop_stops;
      return true;
    }
    model::BenchCommand inward = command;
    inward.seq = Inward(command.seq);
    return inner_.Send(inward);
  }
  std::uint32_t TakeLateStatus() noexcept override {
    const std::uint32_t s = pending_status_;
    pending_status_ = 0;
    return s;
  }
  std::int64_t now_ns() const noexcept override { return Scaled(inner_.now_ns()); }
  runtime::BenchCounters counters() const noexcept override { return inner_.counters(); }
  const char* description() const noexcept override { return "scripted"; }

  static long ThreadCount() {
    long n = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) ++n;
    return n;
  }

  // The commands with the stop flag, in order.
  std::vector<model::BenchCommand> stops() const {
    std::vector<model::BenchCommand> s;
    for (const auto& c : sent)
      if (c.flags & model::kCommandStop) s.push_back(c);
    return s;
  }
  // Commands sent before the first stop: the stop must be newer than all of them.
  std::uint32_t newest_before_stop() const {
    std::uint32_t newest = 0;
    for (const auto& c : sent) {
      if (c.flags & model::kCommandStop) break;
      if (c.seq != 0 && (newest == 0 || model::SeqNewer(c.seq, newest))) newest = c.seq;
    }
    return newest;
  }

 private:
  std::uint32_t Offset() const {
    return first_seq - 1 + (seq_jump_at >= 0 && waits_ >= seq_jump_at ? seq_jump : 0u);
  }
  // The in-process rig counts 1, 2, ...; outward seq skips 0 at the wrap (formats.md).
  static std::uint32_t Add(std::uint32_t seq, std::uint32_t offset) {
    const std::uint32_t s = seq + offset;
    return s < seq ? s + 1 : s;  // wrapped past 0
  }
  std::int64_t Scaled(std::int64_t ns) const {
    return clock_scale == 1.0 ? ns : static_cast<std::int64_t>(static_cast<double>(ns) * clock_scale);
  }
  runtime::BenchSample Outward(runtime::BenchSample s) const {
    s.arrival_ns = Scaled(s.arrival_ns);
    s.seq = Add(s.seq, Offset());
    if (s.applied_seq > extra_lag) s.applied_seq -= extra_lag;
    if (s.applied_seq != 0) s.applied_seq = Add(s.applied_seq, Offset());
    if (!reports_applied) s.applied_seq = 0;
    if (applied_is_own_seq) s.applied_seq = s.seq;
    return s;
  }
  std::uint32_t Inward(std::uint32_t seq) const {
    if (seq == 0) return 0;
    const std::uint32_t offset = Offset();
    const std::uint32_t s = seq - offset;
    return s > seq ? s - 1 : s;
  }

  rig::VirtualRig rig_;
  runtime::InProcessBench inner_;
  long waits_ = 0;
  bool stop_seen_ = false;
  std::uint32_t pending_status_ = 0;
};

}  // namespace pneumo::test
