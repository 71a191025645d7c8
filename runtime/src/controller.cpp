#include "pneumo/runtime/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pneumo/model/monotonic_clock.hpp"

namespace pneumo::runtime {
namespace {

using model::MonotonicNs;

// What ReadLog accepts: finite numbers and positive pressures. Anything else is a sample the
// supervisor trips on, and it is left out so that the log stays readable up to it.
bool Loggable(const model::Measurement& m) {
  return std::isfinite(m.p_P_Pa) && std::isfinite(m.p_N_Pa) && std::isfinite(m.y_m) &&
         std::isfinite(m.v_m_s) && m.p_P_Pa > 0.0 && m.p_N_Pa > 0.0;
}

Percentiles PercentilesOf(std::vector<std::uint32_t> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.p50 = v[(v.size() - 1) / 2];
  p.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(v.size()))) - 1)];
  p.max = v.back();
  return p;
}

Percentiles PercentilesUs(std::vector<std::int64_t> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
    return static_cast<double>(v[std::min(i, v.size() - 1)]) * 1e-3;
  };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.max = static_cast<double>(v.back()) * 1e-3;
  return p;
}

model::Trajectory WithApproach(const model::Trajectory& trajectory, double y_m,
                               const ControllerOptions& options) {
  const double distance_m = std::abs(trajectory.initial_position_m() - y_m);
  if (distance_m <= options.approach_tolerance_m) return trajectory;
  // A quintic move peaks at 15 D / (8 T).
  const double duration_s = std::max(0.5, 15.0 * distance_m / (8.0 * options.approach_velocity_m_s));
  std::vector<model::Segment> segments = {
      {model::Segment::Kind::kMove, duration_s, trajectory.initial_position_m()},
      {model::Segment::Kind::kHold, options.approach_hold_s, 0.0}};
  segments.insert(segments.end(), trajectory.segments().begin(), trajectory.segments().end());
  return model::Trajectory(y_m, std::move(segments));
}

std::string ValueWithUnit(const Trip& trip) {
  char buffer[64];
  switch (trip.reason) {
    case TripReason::kPressureLow:
    case TripReason::kPressureHigh:
    case TripReason::kFrozenPressure:
    case TripReason::kFrozenSensors:
      std::snprintf(buffer, sizeof buffer, " (%.0f Pa)", trip.value);
      return buffer;
    case TripReason::kPositionLimit:
    case TripReason::kFrozenPosition:
    case TripReason::kPositionIgnoresForce:
    case TripReason::kEndStop:
      std::snprintf(buffer, sizeof buffer, " (y = %.4f m)", trip.value);
      return buffer;
    case TripReason::kVelocityLimit:
      std::snprintf(buffer, sizeof buffer, " (v = %.3f m/s)", trip.value);
      return buffer;
    case TripReason::kMissingSamples:
    case TripReason::kLateSamples:
      std::snprintf(buffer, sizeof buffer, " (%.0f in a row)", trip.value);
      return buffer;
    case TripReason::kLinkLoss:
      std::snprintf(buffer, sizeof buffer, " (%.0f missing)", trip.value);
      return buffer;
    case TripReason::kCommandLag:
      std::snprintf(buffer, sizeof buffer, " (%.0f samples)", trip.value);
      return buffer;
    case TripReason::kSeqJump:
      std::snprintf(buffer, sizeof buffer, " from %u to %u", trip.seq_from, trip.seq_to);
      return buffer;
    default: return "";
  }
}

}  // namespace

std::string LoopStats::CommandLagText() const {
  char impossible[128] = "";
  if (lag_impossible > 0)
    std::snprintf(impossible, sizeof impossible,
                  "; bench fault: %zu samples report applied_seq >= their own seq", lag_impossible);
  if (lag_known == 0)
    return std::string(lag_impossible > 0 ? "unknown" : "unknown (the bench leaves applied_seq 0)") +
           impossible;
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "p50 %.0f, max %.0f samples", command_lag.p50,
                command_lag.max);
  return buffer + std::string(impossible);
}

std::string BrakeReport::Text() const {
  char buffer[160];
  switch (end) {
    case BrakeEnd::kNone: return "";
    case BrakeEnd::kRest:
      std::snprintf(buffer, sizeof buffer, "braked %.3f s to rest", duration_s);
      return buffer;
    case BrakeEnd::kTimeLimit:
      std::snprintf(buffer, sizeof buffer, "braked %.3f s (the time limit, |v| %.3f m/s)",
                    duration_s, std::abs(final_v_m_s));
      return buffer;
    case BrakeEnd::kFault:
    case BrakeEnd::kNoSample:
      std::snprintf(buffer, sizeof buffer, "braked %.3f s, cut short by ", duration_s);
      return buffer + std::string(Describe(fault.reason)) + ValueWithUnit(fault);
  }
  return "?";
}

std::string RunReport::StopMessage() const {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "t = %.3f s", stop_time_s);
  const std::string braked = brake.end == BrakeEnd::kNone ? "" : "; " + brake.Text();
  switch (stop) {
    case StopKind::kCompleted: return std::string("completed at ") + buffer;
    case StopKind::kInterrupted: return std::string("interrupted at ") + buffer + braked;
    case StopKind::kTripped:
      return std::string("safety stop at ") + buffer + ": " + Describe(trip.reason) +
             ValueWithUnit(trip) + braked;
  }
  return "?";
}

Controller::Controller(Bench* bench, const model::Gains& gains,
                       const model::Trajectory& trajectory, const ControllerOptions& options)
    : bench_(bench),
      gains_(gains),
      trajectory_(trajectory),
      run_trajectory_(trajectory),
      options_(options),
      law_(gains),
      supervisor_(options.limits) {
  const BrakeOptions& b = options.brake;
  if (!(b.max_time_s > 0.0 && b.max_time_s <= 5.0) || !(b.rest_velocity_m_s > 0.0) ||
      b.rest_samples < 1)
    throw std::invalid_argument(
        "controller: braking needs 0 < max_time_s <= 5 s, rest_velocity_m_s > 0, rest_samples >= 1");
  // A delay that persists moves the arrivals' median after kArrivalWindow / 2 samples: a longer
  // run of late samples could never be seen.
  if (options.limits.max_consecutive_late < 1 ||
      options.limits.max_consecutive_late > static_cast<int>(kArrivalWindow / 2))
    throw std::invalid_argument("controller: max_consecutive_late must be in [1, " +
                                std::to_string(kArrivalWindow / 2) +
                                "] (half the window the arrivals are judged over)");
  if (!(b.bandwidth_rad_s > 0.0 && b.bandwidth_rad_s * gains.controller.sample_time_s <= 0.5))
    throw std::invalid_argument("controller: the brake's bandwidth must be in (0, 0.5 / Ts]");
  // dF/du from eq. 14's B0 (of s'' per V, with lambda = 0 s'' = dF/dt / M) at mid-stroke and
  // mid-pressure, both signs of u averaged. Poles of v' = F / M, F' = b k (-c v - F) at -w, -w:
  // b k = 2 w, c = w M / 2.
  const model::Model& nominal = gains_.model;
  const model::ActuatorParams<double> a = model::ParamsOf(gains_.model);
  const double p_mid = 0.5 * (nominal.supply_pressure_Pa + nominal.exhaust_pressure_Pa);
  const model::State mid{.p_P_Pa = p_mid, .p_N_Pa = p_mid, .v_m_s = 0.0, .y_m = 0.0};
  const double b_N_per_s_V =
      0.5 *
      (model::NominalDriftAndGain(a, mid, {}, 0.0, +1).B0 +
       model::NominalDriftAndGain(a, mid, {}, 0.0, -1).B0) *
      nominal.mechanics.mass_kg;
  if (!(b_N_per_s_V > 0.0) || !std::isfinite(b_N_per_s_V))
    throw std::invalid_argument("controller: the model gives no force per volt to brake with");
  brake_k_V_per_N_ = 2.0 * b.bandwidth_rad_s / b_N_per_s_V;
  brake_c_N_s_per_m_ = b.bandwidth_rad_s * nominal.mechanics.mass_kg / 2.0;
}

Controller::~Controller() = default;

void Controller::Prepare() {
  const double Ts = gains_.controller.sample_time_s;
  // The longest approach: across the whole stroke (WithApproach's duration), then the hold.
  const double approach_s =
      std::max(0.5, 15.0 * gains_.model.geometry.stroke_m / (8.0 * options_.approach_velocity_m_s)) +
      options_.approach_hold_s;
  // ... and braking after a trip at the last sample.
  const double brake_s = options_.brake.enabled ? options_.brake.max_time_s : 0.0;
  const std::size_t n = static_cast<std::size_t>(
                            std::floor((trajectory_.duration_s() + approach_s + brake_s) / Ts + 1e-9)) + 1;
  log_ = std::make_unique<SampleLog>(options_.log_ring_capacity, n + 8);
  jitter_ns_.clear();
  compute_ns_.clear();
  lag_.clear();
  jitter_ns_.reserve(n + 8);
  compute_ns_.reserve(n + 8);
  lag_.reserve(n + 8);
  (void)trajectory_.At(0.0);  // touch the code and data once before the loop
  log_->StartDrain();
}

void Controller::Begin(const BenchSample& first) {
  const double Ts = gains_.controller.sample_time_s;
  run_trajectory_ = WithApproach(trajectory_, first.measurement.y_m, options_);
  last_index_ = static_cast<std::size_t>(std::floor(run_trajectory_.duration_s() / Ts + 1e-9));
  // The bench's own period (CheckSampleTime has held it within a few percent of Ts).
  const double bench_Ts = bench_->sample_time_s();
  period_ns_ = std::llround((bench_Ts > 0.0 && std::isfinite(bench_Ts) ? bench_Ts : Ts) * 1e9);
  tolerance_ns_ = std::llround(options_.limits.late_tolerance_fraction * Ts * 1e9);
  law_.Reset();
  supervisor_.Reset();
  first_ = first;
  seq0_ = first.seq;
  last_seq_ = first.seq == 1 ? 0u : first.seq - 1;  // the first sample has gap 1
  last_sent_seq_ = 0;
  stop_sent_ = false;
  offset_ns_ = first.arrival_ns;
  arrival_count_ = 0;
  last_arrival_ns_ = first.arrival_ns;
  timeouts_since_sample_ = 0;
  stats_ = {};
  stop_ = StopKind::kCompleted;
  trip_ = {};
  braking_ = false;
  brake_ = {};
}

std::uint32_t Controller::FreshSeq() const noexcept {
  if (last_sent_seq_ == 0 || model::SeqNewer(last_seq_, last_sent_seq_)) return last_seq_;
  return model::NextSeq(last_sent_seq_);
}

void Controller::Send(const model::BenchCommand& command) noexcept {
  if (command.flags & model::kCommandStop) {
    // The counters as of the first stop: what the link did during the run, not after it.
    (void)bench_->Send(command);
    stats_.bench = bench_->counters();
    stop_sent_ = true;
    for (int i = 1; i < kStopRepeats; ++i) (void)bench_->Send(command);
  } else {
    (void)bench_->Send(command);
  }
  last_sent_seq_ = command.seq;
}

bool Controller::Process(const BenchSample& sample, Trip* trip) noexcept {
  const std::int64_t received_ns = MonotonicNs();
  const std::uint32_t gap = model::SeqSteps(last_seq_, sample.seq);
  // Periods since the previous sample arrived, rounded up: how far seq may honestly have moved.
  const std::int64_t elapsed_periods =
      (sample.arrival_ns - last_arrival_ns_ + period_ns_ - 1) / period_ns_;
  if (stats_.samples > 0) {
    if (const Trip jump = supervisor_.CheckSeqJump(last_seq_, sample.seq, gap, elapsed_periods)) {
      // Not a sample: no law step, no log record; the stop answers the bench's current seq.
      *trip = jump;
      if (braking_) {
        EndBrake(BrakeEnd::kFault, jump, static_cast<double>(model::SeqSteps(seq0_, last_seq_) + 1) *
                                             gains_.controller.sample_time_s);
      } else {
        trip_ = jump;
        stop_ = StopKind::kTripped;
      }
      Send({.seq = sample.seq, .u_V = 0.0, .flags = model::kCommandStop});
      return true;
    }
  }
  stats_.missed += gap - 1;
  const std::uint32_t index = model::SeqSteps(seq0_, sample.seq);
  const double t_s = static_cast<double>(index) * gains_.controller.sample_time_s;

  // Late against the arrivals before it (formats.md: judged over a window, never from two).
  const std::int64_t relative_ns = sample.arrival_ns - static_cast<std::int64_t>(index) * period_ns_;
  const bool late = arrival_count_ > 0 && relative_ns - offset_ns_ > tolerance_ns_;
  arrival_offsets_[arrival_count_ % kArrivalWindow] = relative_ns;
  ++arrival_count_;
  {
    const std::size_t n = std::min(arrival_count_, kArrivalWindow);
    std::copy_n(arrival_offsets_.begin(), n, offsets_scratch_.begin());
    std::nth_element(offsets_scratch_.begin(), offsets_scratch_.begin() + n / 2,
                     offsets_scratch_.begin() + n);
    offset_ns_ = offsets_scratch_[n / 2];
  }
  if (late) ++stats_.late;
  if (gap == 1 && stats_.samples > 0 && jitter_ns_.size() < jitter_ns_.capacity()) {
    jitter_ns_.push_back(std::abs(sample.arrival_ns - last_arrival_ns_ - period_ns_));
  }
  last_arrival_ns_ = sample.arrival_ns;
  last_seq_ = sample.seq;
  timeouts_since_sample_ = 0;

  const model::Measurement& m = sample.measurement;
  last_y_m_ = m.y_m;
  last_v_m_s_ = m.v_m_s;
  model::ReferencePoint ref = braking_ ? model::ReferencePoint{brake_.hold_y_m, 0.0, 0.0, 0.0}
                                       : run_trajectory_.At(t_s);
  model::LawOutput out = braking_ ? BrakeOutput(m) : law_.Step(m, ref);
  Trip found = supervisor_.Check(m, gap, late, out.u_V);
  // formats.md's latency: with no delay, measurement n reports the command of n - 1 applied.
  const bool lag_known = sample.applied_seq != 0 && model::SeqNewer(sample.seq, sample.applied_seq);
  // Not a lag: a command applied before the measurement it answers existed (the bench's fault).
  if (sample.applied_seq != 0 && !lag_known) ++stats_.lag_impossible;
  const std::uint32_t lag = lag_known ? model::SeqSteps(sample.applied_seq, sample.seq) - 1 : 0u;
  if (lag_known) {
    ++stats_.lag_known;
    if (lag_.size() < lag_.capacity()) lag_.push_back(lag);
    if (!found) found = supervisor_.CheckLag(lag);
  }
  const bool end = index >= last_index_;
  bool stop = false;
  if (braking_) {
    // A trip braking answers is being answered; any other ends the braking now.
    if (found && !BrakesAfter(found.reason)) {
      EndBrake(BrakeEnd::kFault, found, t_s);
      stop = true;
    } else {
      stop = BrakeDone(m, t_s);
    }
    found = {};
  } else if (found) {
    trip_ = found;
    stop_ = StopKind::kTripped;
    stop_time_s_ = t_s;
    if (options_.brake.enabled && BrakesAfter(found.reason)) {
      StartBrake(m.y_m);
      ref = {brake_.hold_y_m, 0.0, 0.0, 0.0};
      out = BrakeOutput(m);
    } else {
      stop = true;
    }
  } else if (end) {
    stop_ = StopKind::kCompleted;
    stop_time_s_ = t_s;
    stop = true;
  } else {
    stop_time_s_ = t_s;
  }
  const model::BenchCommand command{.seq = sample.seq,
                                    .u_V = stop ? 0.0 : out.u_V,
                                    .flags = stop ? model::kCommandStop : 0u};
  Send(command);
  if (braking_ && !stop) ++brake_.samples;
  const std::int64_t latency_ns = bench_->now_ns() - sample.arrival_ns;
  if (compute_ns_.size() < compute_ns_.capacity()) compute_ns_.push_back(MonotonicNs() - received_ns);

  if (Loggable(m)) {
    const LogRecord record{t_s, command.u_V, m.p_P_Pa, m.p_N_Pa, m.y_m, m.v_m_s, ref.y_m,
                           lag_known ? static_cast<double>(lag) : -1.0,
                           static_cast<double>(latency_ns) * 1e-3};
    // While braking a lost record is only a gap in the log: the stop comes anyway.
    if (!log_->Push(record) && !stop && !braking_) {
      trip_ = {TripReason::kLoggerOverrun, 0.0};
      stop_ = StopKind::kTripped;
      stop_time_s_ = t_s;
      if (options_.brake.enabled) {
        StartBrake(m.y_m);  // the command for this sample is sent: braking from the next
      } else {
        Send({.seq = FreshSeq(), .u_V = 0.0, .flags = model::kCommandStop});
        stop = true;
      }
    }
  }
  ++stats_.samples;
  *trip = trip_;
  if (stop && braking_) braking_ = false;
  return stop;
}

double Controller::DriveForce(const model::Measurement& m) const noexcept {
  const model::Geometry& g = gains_.model.geometry;
  return g.area_P_m2 * m.p_P_Pa - g.area_N_m2 * m.p_N_Pa - gains_.model.mechanics.external_force_N;
}

model::LawOutput Controller::BrakeOutput(const model::Measurement& m) const noexcept {
  const double u_max = gains_.controller.u_max_V;
  model::LawOutput out;
  const double force_N = DriveForce(m);
  const double u = brake_k_V_per_N_ * (-brake_c_N_s_per_m_ * m.v_m_s - force_N);
  out.u_V = std::isfinite(u) ? std::clamp(u, -u_max, u_max) : 0.0;
  out.saturated = std::abs(out.u_V) >= u_max;
  return out;
}

void Controller::StartBrake(double y_m) noexcept {
  braking_ = true;
  rest_count_ = 0;
  brake_ = {};
  brake_.hold_y_m = y_m;
  brake_max_samples_ = static_cast<std::size_t>(
      std::ceil(options_.brake.max_time_s / gains_.controller.sample_time_s - 1e-9));
}

bool Controller::BrakeDone(const model::Measurement& m, double t_s) noexcept {
  // At rest with a drive force that friction holds: the valves can close and it stays.
  const bool rest = std::abs(m.v_m_s) < options_.brake.rest_velocity_m_s &&
                    std::abs(DriveForce(m)) <= gains_.model.mechanics.dry_friction_N;
  rest_count_ = rest ? rest_count_ + 1 : 0;
  if (rest_count_ >= options_.brake.rest_samples) {
    brake_.end = BrakeEnd::kRest;
  } else if (brake_.samples >= brake_max_samples_) {
    brake_.end = BrakeEnd::kTimeLimit;
  } else {
    return false;
  }
  brake_.duration_s = t_s - stop_time_s_;
  brake_.final_v_m_s = m.v_m_s;
  return true;
}

void Controller::EndBrake(BrakeEnd end, const Trip& fault, double t_s) noexcept {
  brake_.end = end;
  brake_.fault = fault;
  brake_.duration_s = t_s - stop_time_s_;
  brake_.final_v_m_s = last_v_m_s_;
  braking_ = false;
}

StopKind Controller::RunLoop(const std::atomic<bool>* interrupt) noexcept {
  BenchSample sample = first_;
  bool have_sample = true;
  for (;;) {
    if (have_sample) {
      Trip trip;
      if (Process(sample, &trip)) break;
      have_sample = false;
    }
    if (!braking_ && interrupt != nullptr && interrupt->load(std::memory_order_relaxed)) {
      stop_ = StopKind::kInterrupted;
      if (options_.brake.enabled) {
        StartBrake(last_y_m_);  // commands from the next sample on
      } else {
        Send({.seq = FreshSeq(), .u_V = 0.0, .flags = model::kCommandStop});
        break;
      }
    }
    // Index (seq - seq_0 steps) of the sample awaited.
    const std::uint32_t next = model::SeqSteps(seq0_, last_seq_) + 1 +
                               static_cast<std::uint32_t>(timeouts_since_sample_);
    const std::int64_t expected_ns = offset_ns_ + static_cast<std::int64_t>(next) * period_ns_;
    const WaitStatus status = bench_->Wait(expected_ns + tolerance_ns_, &sample);
    // A late measurement's status bits count (formats.md): with the sample's own, or alone.
    const std::uint32_t late_status = bench_->TakeLateStatus();
    if (status == WaitStatus::kSample) {
      sample.measurement.status |= late_status;
      have_sample = true;
      continue;
    }
    Trip trip = supervisor_.CheckStatus(late_status, last_y_m_);
    switch (status) {
      case WaitStatus::kSample: break;
      case WaitStatus::kTimeout: {
        ++stats_.timeouts;
        ++timeouts_since_sample_;
        const Trip missing = supervisor_.Missing();
        if (!trip) trip = missing;
        break;
      }
      case WaitStatus::kBadSensor:
        if (!trip) trip = {TripReason::kNonFiniteSensor, 0.0};
        break;
      case WaitStatus::kClosed:
        if (!trip) trip = {TripReason::kBenchClosed, 0.0};
        break;
    }
    if (trip) {
      const double t_s = static_cast<double>(next) * gains_.controller.sample_time_s;
      if (braking_) {
        EndBrake(BrakeEnd::kNoSample, trip, t_s);
      } else {
        trip_ = trip;
        stop_ = StopKind::kTripped;
        stop_time_s_ = t_s;
      }
      Send({.seq = FreshSeq(), .u_V = 0.0, .flags = model::kCommandStop});
      break;
    }
  }
  if (!stop_sent_) stats_.bench = bench_->counters();
  ConfirmStop();
  return stop_;
}

void Controller::ConfirmStop() noexcept {
  if (!stop_sent_) return;
  std::uint32_t newest = last_sent_seq_;
  for (int i = 0; i < kStopConfirmPeriods; ++i) {
    BenchSample sample;
    const WaitStatus status = bench_->Wait(bench_->now_ns() + period_ns_, &sample);
    if (status == WaitStatus::kClosed) return;  // the bench has stopped
    if (status == WaitStatus::kBadSensor) {  // still sending (non-finite values): not stopped
      newest = model::NextSeq(newest);
    } else if (status == WaitStatus::kSample && model::SeqNewer(sample.seq, newest)) {
      newest = sample.seq;
    } else {
      continue;
    }
    ++stats_.stop_resends;
    SendStop(bench_, newest);
  }
}

RunReport Controller::Finish() {
  RunReport report;
  report.stop = stop_;
  report.trip = trip_;
  report.stop_time_s = stop_time_s_;
  report.brake = brake_;
  report.stats = stats_;
  report.stats.jitter_us = PercentilesUs(jitter_ns_);
  report.stats.compute_us = PercentilesUs(compute_ns_);
  report.stats.command_lag = PercentilesOf(lag_);
  report.log = log_ ? log_->Finish() : model::RigLog{};
  model::RigLog& log = report.log;
  const model::Model& m = gains_.model;
  log.rig = std::string("pneumo-run on ") + bench_->description();
  log.mass_kg = options_.carriage_mass_kg > 0.0 ? options_.carriage_mass_kg : m.mechanics.mass_kg;
  if (!(options_.carriage_mass_kg > 0.0))
    log.metadata.emplace_back("mass_source",
                              "the gains' nominal mass: pneumo-run was not told the carriage's "
                              "(--mass-kg)");
  log.supply_pressure_Pa = m.supply_pressure_Pa;
  log.exhaust_pressure_Pa = m.exhaust_pressure_Pa;
  log.temperature_K = m.gas.temperature_K;
  log.sample_time_s = gains_.controller.sample_time_s;
  const model::ControllerSettings& c = gains_.controller;
  char controller[160];
  std::snprintf(controller, sizeof controller,
                "twisting alpha_m=%g alpha_M=%g lambda_per_s=%g u_max_V=%g", c.alpha_m,
                c.alpha_M, c.lambda_per_s, c.u_max_V);
  log.metadata.emplace_back("controller", controller);
  if (!options_.gains_name.empty()) log.metadata.emplace_back("gains", options_.gains_name);
  if (options_.unverified) log.metadata.emplace_back("unverified", "true");
  for (const auto& line : options_.metadata) log.metadata.push_back(line);
  log.metadata.emplace_back("columns",
                            "command_lag = seq - 1 - applied_seq (-1: unknown), latency = "
                            "measurement arrival to command sent");
  log.metadata.emplace_back("stop", report.StopMessage());
  log.metadata.emplace_back("samples_missed", std::to_string(stats_.missed));
  log.metadata.emplace_back("samples_late", std::to_string(stats_.late));
  log.metadata.emplace_back("datagrams_dropped", std::to_string(stats_.bench.dropped()));
  log.metadata.emplace_back("command_lag", report.stats.CommandLagText());
  if (stats_.stop_resends > 0)
    log.metadata.emplace_back("stop_resent", std::to_string(stats_.stop_resends) +
                                                 " times: the bench sent measurements after the stop");
  // Tracking is the trajectory's: braking after a trip or Ctrl-C holds another reference.
  std::size_t tracked = log.size();
  if (brake_.end != BrakeEnd::kNone)
    while (tracked > 0 && log.t_s[tracked - 1] > stop_time_s_ + 1e-9) --tracked;
  const auto prefix = [tracked](const std::vector<double>& v) {
    return std::span<const double>(v.data(), std::min(tracked, v.size()));
  };
  report.metrics =
      ComputeTrackingMetrics(run_trajectory_, prefix(log.t_s), prefix(log.y_m), prefix(log.y_ref_m));
  return report;
}

}  // namespace pneumo::runtime
