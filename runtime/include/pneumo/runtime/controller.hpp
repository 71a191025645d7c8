// The runtime controller: a fixed-period loop driven by the bench's clock.
//
//   per sample:  wait for the measurement (deadline: its expected arrival + late tolerance)
//                -> law (model::TwistingLaw::Step, the one implementation of eq. 12-18)
//                -> safety (Supervisor) -> send the command -> push the sample to the logger
//
// RunLoop() allocates nothing, throws nothing, does no I/O but the bench's datagrams and takes
// no lock; everything that may (the trajectory, the buffers, the logger thread, the report)
// happens in Prepare() and Finish(). The reference is evaluated at t = (seq - seq_0) Ts, the
// bench's sample clock, so a lost sample does not shift it.
//
// A trip that leaves the sensors the law needs (v and the pressures) trustworthy — a frozen
// position, the position or velocity limit, Ctrl-C, a logger overrun — is answered by braking
// first: a force loop with a velocity loop around it (BrakeOptions) brings the carriage to rest,
// or brake.max_time_s passes, and only then the stop (valves to null) is sent.
// With the valves at null alone, a carriage at 0.6 m/s coasts ~0.1 m on its air springs. Any
// other fault, or any fault during braking, sends the stop at once. See BrakesAfter().
//
// If the first measured position is more than approach_tolerance_m from the trajectory's start,
// a quintic move there (peak approach_velocity_m_s) and a hold of approach_hold_s are put in
// front of it: a bench's carriage starts where it was left.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pneumo/model/gains.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/runtime/bench.hpp"
#include "pneumo/runtime/sample_log.hpp"
#include "pneumo/runtime/supervisor.hpp"
#include "pneumo/runtime/tracking_metrics.hpp"

namespace pneumo::runtime {

struct BrakeOptions {
  bool enabled{true};
  double max_time_s{0.3};           // then the stop, at rest or not
  double rest_velocity_m_s{0.01};   // |v| below this, and |F| below the model's dry friction
  int rest_samples{3};              // ... this many samples in a row: at rest, and it stays
  // The brake is a force loop on the pressures' drive force F = S_P p_P - S_N p_N - F_ext with
  // a velocity loop around it: u = k (-c v - F), clipped; k and c from the nominal model put
  // both poles of (v, F) at -bandwidth (critically damped), so that it ends at rest with F ~ 0
  // and the carriage stays there once the valves close.
  double bandwidth_rad_s{40.0};
};

struct ControllerOptions {
  SafetyLimits limits;               // usually DefaultSafetyLimits(gains.model)
  BrakeOptions brake;
  double approach_velocity_m_s{0.2};
  double approach_tolerance_m{0.002};
  double approach_hold_s{0.5};
  std::size_t log_ring_capacity{4096};  // samples between two drains of the logger thread
  bool unverified{false};            // written in the log metadata as "unverified: true"
  std::string gains_name;            // written in the log metadata when not empty
  std::vector<std::pair<std::string, std::string>> metadata;  // more log metadata lines
  // The mass on the carriage, the log's mass_kg (formats.md: what the operator put on it, the
  // prior identify starts from); 0: not known, the gains' nominal mass is written and said so.
  double carriage_mass_kg{0.0};
};

enum class StopKind { kCompleted, kTripped, kInterrupted };

struct Percentiles {
  double p50{}, p99{}, max{};
};

struct LoopStats {
  std::size_t samples{};       // answered
  std::size_t missed{};        // seq numbers never received (lost, or overtaken)
  std::size_t late{};          // received after expected arrival + tolerance
  std::size_t timeouts{};      // periods that passed without a sample
  Percentiles jitter_us;       // |arrival interval - Ts| between consecutive samples
  Percentiles compute_us;      // sample received -> command sent
  std::size_t stop_resends{};  // measurements after the stop, each answered by another stop
  std::size_t lag_known{};     // samples whose applied_seq said which command was applied
  std::size_t lag_impossible{};  // applied_seq >= seq: a command applied before it was sent
  Percentiles command_lag;     // n - 1 - applied_seq over those, in samples
  BenchCounters bench;
  // "p50 0, max 1 samples", or "unknown (...)" when the bench leaves applied_seq 0.
  std::string CommandLagText() const;
};

enum class BrakeEnd { kNone, kRest, kTimeLimit, kFault, kNoSample };

struct BrakeReport {
  BrakeEnd end{BrakeEnd::kNone};  // kNone: no braking (the stop was sent at once)
  std::size_t samples{};          // commands sent while braking
  double duration_s{};            // from the trip to the stop
  double hold_y_m{};              // the position held
  double final_v_m_s{};           // the last measured velocity before the stop
  Trip fault;                     // kFault / kNoSample: what cut it short
  // "braked 0.052 s to rest", "braked 0.300 s (time limit, |v| 0.031 m/s)", "" when none.
  std::string Text() const;
};

struct RunReport {
  StopKind stop{StopKind::kCompleted};
  Trip trip;
  double stop_time_s{};        // trajectory time of the trip (or of the last sample)
  BrakeReport brake;
  LoopStats stats;
  TrackingMetrics metrics;
  model::RigLog log;           // pneumo.log/1 with metadata and y_ref, up to the last sample
  std::vector<std::string> waived;  // what --allow-unverified let through (from the gate)
  std::string proof;                // what the certificate proves, in words (from the gate)
  // "completed", "interrupted at t = 1.204 s" or "safety stop at t = 2.100 s: pressure below
  // the limit (61234 Pa)".
  std::string StopMessage() const;
};

class Controller {
 public:
  // `bench` must outlive the controller. Throws std::invalid_argument for unusable gains.
  Controller(Bench* bench, const model::Gains& gains, const model::Trajectory& trajectory,
             const ControllerOptions& options);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // Before the bench starts: reserves every buffer (for the trajectory and the longest approach
  // the stroke allows) and starts the logger thread, so that the bench's first sample finds
  // the controller ready.
  void Prepare();
  // With the bench's first (unanswered) sample: the trajectory to run (with the approach) and
  // the loop's state. Quick: nothing but the approach's few segments is allocated.
  void Begin(const BenchSample& first);
  // Both, for a bench that is already running.
  void Prepare(const BenchSample& first) {
    Prepare();
    Begin(first);
  }
  // The loop, until the trajectory ends, a trip, or *interrupt becomes true (may be null).
  [[nodiscard]] StopKind RunLoop(const std::atomic<bool>* interrupt) noexcept;
  // After the loop: joins the logger and builds the report.
  RunReport Finish();

  const model::Trajectory& trajectory() const { return run_trajectory_; }

 private:
  struct Sample;
  [[nodiscard]] bool Process(const BenchSample& sample, Trip* trip) noexcept;
  // A seq for a stop newer than every command sent: the newest measurement's when it is not
  // answered yet, else the one after the last command (after a timeout, a NaN, Ctrl-C).
  std::uint32_t FreshSeq() const noexcept;
  void Send(const model::BenchCommand& command) noexcept;
  // Braking from this sample on; y_m is logged as the reference while braking.
  void StartBrake(double y_m) noexcept;
  model::LawOutput BrakeOutput(const model::Measurement& m) const noexcept;
  double DriveForce(const model::Measurement& m) const noexcept;  // S_P p_P - S_N p_N - F_ext
  // True when braking should end with this sample (rest or time limit), recording why.
  bool BrakeDone(const model::Measurement& m, double t_s) noexcept;
  // After the stop, for kStopConfirmPeriods periods: a measurement newer than the stop means
  // the bench did not get it (a burst took every copy), and is answered with another stop.
  void ConfirmStop() noexcept;
  static constexpr int kStopConfirmPeriods = 25;
  // Braking cut short by a fault (or no sample): the stop goes at once.
  void EndBrake(BrakeEnd end, const Trip& fault, double t_s) noexcept;

  Bench* bench_;
  model::Gains gains_;
  model::Trajectory trajectory_;
  model::Trajectory run_trajectory_;
  ControllerOptions options_;
  model::TwistingLaw law_;
  Supervisor supervisor_;
  std::unique_ptr<SampleLog> log_;

  // Loop state (plain numbers: the loop only reads and writes these).
  BenchSample first_;
  std::int64_t period_ns_{};
  std::int64_t tolerance_ns_{};
  // Expected arrivals: offset_ns_ + (seq - seq_0) period_ns_, period_ns_ the bench's (its start
  // window's median) and offset_ns_ the median of the last kArrivalWindow arrivals' offsets, so
  // that a clock a little off the gains' Ts, or one early sample, does not make all late.
  static constexpr std::size_t kArrivalWindow = 63;
  std::int64_t offset_ns_{};
  std::array<std::int64_t, kArrivalWindow> arrival_offsets_{}, offsets_scratch_{};
  std::size_t arrival_count_{};
  std::uint32_t seq0_{}, last_seq_{};
  std::uint32_t last_sent_seq_{};   // of the last command sent (0: none yet)
  bool stop_sent_{};
  std::int64_t last_arrival_ns_{};
  double last_y_m_{};               // of the last sample used (for an end stop reported late)
  std::size_t last_index_{};        // seq - seq_0 of the last sample of the trajectory
  std::size_t timeouts_since_sample_{};
  StopKind stop_{StopKind::kCompleted};
  Trip trip_;
  double stop_time_s_{};
  LoopStats stats_;
  std::vector<std::int64_t> jitter_ns_, compute_ns_;  // reserved in Prepare
  std::vector<std::uint32_t> lag_;
  bool logger_overrun_{};
  bool braking_{};
  int rest_count_{};
  std::size_t brake_max_samples_{};
  BrakeReport brake_;
  double last_v_m_s_{};
  double brake_k_V_per_N_{}, brake_c_N_s_per_m_{};
};

}  // namespace pneumo::runtime
