// The README's Safety table: each fault injected on the in-process virtual rig (simulated
// clock, 4 ms) mid-move, at t = 1.2 s where the paper trajectory's carriage runs at ~0.34 m/s,
// under the hand-tuned gains. For each: when the runtime saw it, when the valves were at null,
// how far the carriage went from the fault's onset (its true position, the rig's), and whether
// it was at rest 1 s later. Run: build/benchmarks/pneumo_safety_stops
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pneumo/runtime/in_process_bench.hpp"
#include "pneumo/runtime/session.hpp"
#include "runtime/faulty_plant.hpp"
#include "runtime/runtime_test_support.hpp"

namespace pneumo::runtime {
namespace {

constexpr long kOnset = 300;
constexpr double kTs = 0.004;

// The link dies both ways from a sample on: the bench runs on, its watchdog nulling the valves.
class SilentBench final : public Bench {
 public:
  SilentBench(InProcessBench* inner, long silent_after) : inner_(inner), silent_after_(silent_after) {}
  BenchSample Start(const std::atomic<bool>* interrupt) override { return inner_->Start(interrupt); }
  double sample_time_s() const override { return inner_->sample_time_s(); }
  WaitStatus Wait(std::int64_t deadline_ns, BenchSample* out) noexcept override {
    const WaitStatus s = inner_->Wait(deadline_ns, out);
    if (stop_sent_) ++periods_after_stop_;
    return ++samples_ >= silent_after_ ? WaitStatus::kTimeout : s;
  }
  bool Send(const model::BenchCommand& command) noexcept override {
    stop_sent_ = stop_sent_ || (command.flags & model::kCommandStop) != 0;
    return samples_ >= silent_after_ ? true : inner_->Send(command);
  }
  // The bench's periods that passed while the controller listened after its stop (the rig ran on).
  long periods_after_stop() const { return periods_after_stop_; }
  std::int64_t now_ns() const noexcept override { return inner_->now_ns(); }
  BenchCounters counters() const noexcept override { return inner_->counters(); }
  const char* description() const noexcept override { return "sim, silent"; }

 private:
  InProcessBench* inner_;
  long silent_after_;
  long samples_{};
  bool stop_sent_{};
  long periods_after_stop_{};
};

struct Case {
  const char* fault;
  std::function<void(FaultyPlant*, SafetyLimits*)> inject;
  long silent_after{-1};
  bool brake{true};
  bool onset_at_trip{false};  // a limit crossed by the motion itself: measured from the trip
};

void Measure(const Case& c) {
  auto rig = std::make_unique<Rig>();
  std::vector<model::State> trace;
  rig->plant.trace = &trace;
  rig->plant.interrupt = &rig->interrupt;
  SafetyLimits limits = DefaultSafetyLimits(test::PaperModel());
  c.inject(&rig->plant, &limits);
  InProcessBench in_process = rig->Bench(-0.125);
  SilentBench silent(&in_process, c.silent_after);
  Bench* bench = c.silent_after >= 0 ? static_cast<Bench*>(&silent) : &in_process;
  SessionOptions options;
  options.gate.allow_unverified = true;
  options.use_custom_limits = true;
  options.limits = limits;
  options.controller.brake.enabled = c.brake;
  const RunReport r = RunSession(bench, test::HandTunedGains(), "hand.json",
                                 model::PaperTrajectory(), options, &rig->interrupt);
  // trace[k] is the state after period k, i.e. at sample k + 1.
  const long controlled = static_cast<long>(trace.size());
  // Valves at null until 1 s after the stop (the silent rig ran on while the controller listened).
  const long after_stop = c.silent_after >= 0 ? silent.periods_after_stop() : 0;
  for (long k = after_stop; k < 250; ++k) rig->plant.Advance(0.0, kTs);
  const long trip = std::lround(r.stop_time_s / kTs);
  const long onset = c.onset_at_trip ? trip : kOnset;
  const double y0 = trace[onset - 1].y_m;
  double travel = 0.0;
  for (std::size_t k = onset - 1; k < trace.size(); ++k)
    travel = std::max(travel, std::abs(trace[k].y_m - y0));
  const double seen_ms = static_cast<double>(trip - onset) * kTs * 1e3;
  double null_ms = seen_ms + r.brake.duration_s * 1e3;
  std::string how = r.brake.end == BrakeEnd::kNone ? "stop at once" : r.brake.Text();
  if (c.silent_after >= 0) {  // no stop reaches the bench: its watchdog nulls the valves
    null_ms = model::kDefaultWatchdogSamples * kTs * 1e3;
    how = "the bench's watchdog (the runtime's stop cannot reach it)";
  }
  std::printf("| %s | %s | %.0f ms | %.0f ms | %.1f mm | %.1f mm/s | %s |\n", c.fault,
              r.stop == StopKind::kInterrupted ? "Ctrl-C" : Describe(r.trip.reason), seen_ms,
              null_ms, travel * 1e3, std::abs(trace.back().v_m_s) * 1e3, how.c_str());
  (void)controlled;
}

}  // namespace
}  // namespace pneumo::runtime

int main() {
  using namespace pneumo::runtime;
  using pneumo::model::kStatusEndStop;
  std::printf("| fault at t = 1.2 s (0.34 m/s) | tripped on | seen after | valves at null after | "
              "travel from onset | \\|v\\| 1 s later | how |\n|---|---|---|---|---|---|---|\n");
  const std::vector<Case> cases = {
      {"p_N reads NaN", [](FaultyPlant* p, SafetyLimits*) { p->nan_after = kOnset; }},
      {"all sensors frozen", [](FaultyPlant* p, SafetyLimits*) { p->freeze_after = kOnset; }},
      {"position sensor frozen", [](FaultyPlant* p, SafetyLimits*) { p->freeze_y_after = kOnset; }},
      {"position sensor frozen, --no-brake",
       [](FaultyPlant* p, SafetyLimits*) { p->freeze_y_after = kOnset; }, -1, false},
      {"p_P reads 2 bar high", [](FaultyPlant* p, SafetyLimits*) { p->pressure_jump_after = kOnset; }},
      {"bench reports an end stop",
       [](FaultyPlant* p, SafetyLimits*) {
         p->status_after = kOnset;
         p->status_bits = kStatusEndStop;
       }},
      {"velocity above a 0.3 m/s limit (from the trip)",
       [](FaultyPlant*, SafetyLimits* l) { l->velocity_limit_m_s = 0.3; }, -1, true, true},
      {"Ctrl-C", [](FaultyPlant* p, SafetyLimits*) { p->interrupt_after = kOnset; }},
      {"link silent both ways", [](FaultyPlant*, SafetyLimits*) {}, kOnset},
  };
  for (const Case& c : cases) Measure(c);
  return 0;
}
