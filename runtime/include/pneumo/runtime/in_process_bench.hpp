// A bench in the same process: drives a model::Plant (rig::VirtualRig, model::ModelPlant) as the
// clock master, either as fast as it can in simulated time or in real time at the sample period
// (absolute clock_nanosleep on CLOCK_MONOTONIC). It keeps the watchdog of formats.md: with no
// command for `watchdog_samples` samples it holds u = 0 and sets status bit 2.
//
// Each Wait() first advances the plant by one period with the newest command (zero-order hold,
// the command taking effect at the sample it answers, as in validate's simulation), then samples
// the sensors. A command with the stop flag ends the run: the next Wait() returns kClosed.
#pragma once

#include <cstdint>
#include <string>

#include "pneumo/model/plant.hpp"
#include "pneumo/runtime/bench.hpp"

namespace pneumo::runtime {

enum class Clock { kSimulated, kRealTime };

struct InProcessBenchOptions {
  double sample_time_s{0.004};
  double initial_position_m{0.0};  // the plant is Reset() here by Start()
  Clock clock{Clock::kSimulated};
  int watchdog_samples{model::kDefaultWatchdogSamples};
};

class InProcessBench final : public Bench {
 public:
  // `plant` must outlive the bench. Throws std::invalid_argument for a non-positive sample time.
  InProcessBench(model::Plant* plant, const InProcessBenchOptions& options);
  InProcessBench(const InProcessBench&) = delete;
  InProcessBench& operator=(const InProcessBench&) = delete;

  BenchSample Start(const std::atomic<bool>* interrupt) override;
  double sample_time_s() const override { return options_.sample_time_s; }
  [[nodiscard]] WaitStatus Wait(std::int64_t deadline_ns, BenchSample* out) noexcept override;
  [[nodiscard]] bool Send(const model::BenchCommand& command) noexcept override;
  std::int64_t now_ns() const noexcept override;
  BenchCounters counters() const noexcept override { return counters_; }
  const char* description() const noexcept override { return description_.c_str(); }

 private:
  BenchSample Sample() noexcept;

  model::Plant* plant_;
  InProcessBenchOptions options_;
  std::string description_;
  std::int64_t period_ns_{};
  std::int64_t start_ns_{};  // CLOCK_MONOTONIC at sample 0 (real time)
  std::uint32_t seq_{};
  double u_V_{};                   // applied over the next period
  std::uint32_t command_seq_{};    // of the command that set u_V_ (0: none, or the watchdog's)
  std::uint32_t applied_seq_{};    // of the command applied over the period just ended
  bool has_new_command_{};
  int samples_without_command_{};
  bool stopped_{};
  BenchCounters counters_;
};

}  // namespace pneumo::runtime
