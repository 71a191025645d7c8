#include "pneumo/runtime/supervisor.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace pneumo::runtime {

SafetyLimits DefaultSafetyLimits(const model::Model& model) {
  SafetyLimits limits;
  const double half_stroke_m = 0.5 * model.geometry.stroke_m;
  limits.position_limit_m = half_stroke_m - std::max(0.02, 0.05 * model.geometry.stroke_m);
  constexpr double kPressureMargin_Pa = 0.3e5;
  limits.min_pressure_Pa = model.exhaust_pressure_Pa - kPressureMargin_Pa;
  limits.max_pressure_Pa = model.supply_pressure_Pa + kPressureMargin_Pa;
  limits.frozen_model = {.area_P_m2 = model.geometry.area_P_m2,
                         .area_N_m2 = model.geometry.area_N_m2,
                         .external_force_N = model.mechanics.external_force_N,
                         .max_mass_kg = 2.0 * model.mechanics.mass_kg,
                         .max_friction_N = 1.9 * model.mechanics.dry_friction_N + 20.0};
  return limits;
}

const char* Describe(TripReason reason) noexcept {
  switch (reason) {
    case TripReason::kNone: return "no trip";
    case TripReason::kEndStop: return "the bench reports an end stop touched (status bit 0)";
    case TripReason::kBenchSensorFault: return "the bench reports a sensor fault (status bit 1)";
    case TripReason::kBenchWatchdog:
      return "the bench's watchdog tripped: commands did not reach it (status bit 2)";
    case TripReason::kNonFiniteSensor: return "a non-finite sensor value";
    case TripReason::kPressureLow: return "a chamber pressure below the limit";
    case TripReason::kPressureHigh: return "a chamber pressure above the limit";
    case TripReason::kPositionLimit: return "the position beyond the soft limit";
    case TripReason::kVelocityLimit: return "the velocity beyond the limit";
    case TripReason::kFrozenSensors:
      return "frozen sensors (both pressures repeat bit for bit)";
    case TripReason::kFrozenPressure: return "a frozen pressure sensor (identical samples)";
    case TripReason::kFrozenPosition:
      return "a frozen position sensor (identical samples while commanding motion)";
    case TripReason::kPositionIgnoresForce:
      return "a frozen position sensor (y repeats while the chamber pressures must move the "
             "carriage)";
    case TripReason::kMissingSamples: return "measurements missing several samples in a row";
    case TripReason::kLinkLoss: return "too many measurements lost in the recent window";
    case TripReason::kLateSamples: return "measurements late several samples in a row";
    case TripReason::kBenchClosed: return "the bench closed the link";
    case TripReason::kLoggerOverrun: return "the logger fell behind (a sample would be lost)";
    case TripReason::kSeqJump: return "the measurement seq jumped";
    case TripReason::kCommandLag:
      return "commands take effect too late (lag n - 1 - applied_seq above the budget)";
  }
  return "?";
}

Supervisor::Supervisor(const SafetyLimits& limits) : limits_(limits) {
  limits_.loss_window_samples = std::clamp(limits_.loss_window_samples, 1, 64);
}

void Supervisor::Reset() {
  has_previous_ = false;
  previous_ = {};
  same_p_P_ = same_p_N_ = same_y_ = 0;
  push_sign_ = 0;
  consecutive_missing_ = consecutive_late_ = 0;
  history_ = 0;
}

Trip Supervisor::CheckLoss() noexcept {
  const int window = limits_.loss_window_samples;
  const std::uint64_t mask = window >= 64 ? ~0ull : (1ull << window) - 1;
  const int missing = std::popcount(history_ & mask);
  if (missing > limits_.max_missing_in_window)
    return {TripReason::kLinkLoss, static_cast<double>(missing)};
  return {};
}

Trip Supervisor::Missing() noexcept {
  // The window is updated from the seq gap when the next sample comes; a run of timeouts is
  // judged here so that a bench that went silent trips after max_consecutive_missing periods.
  ++consecutive_missing_;
  if (consecutive_missing_ >= limits_.max_consecutive_missing)
    return {TripReason::kMissingSamples, static_cast<double>(consecutive_missing_)};
  return {};
}

Trip Supervisor::CheckSeqJump(std::uint32_t previous_seq, std::uint32_t seq, std::uint32_t gap,
                              std::int64_t elapsed_periods) const noexcept {
  if (static_cast<std::int64_t>(gap) <= std::max<std::int64_t>(elapsed_periods, 1) +
                                             limits_.seq_jump_slack_samples)
    return {};
  Trip trip{TripReason::kSeqJump, static_cast<double>(gap)};
  trip.seq_from = previous_seq;
  trip.seq_to = seq;
  return trip;
}

Trip Supervisor::CheckLag(std::uint32_t lag_samples) const noexcept {
  if (static_cast<std::int64_t>(lag_samples) <= limits_.max_command_lag_samples) return {};
  return {TripReason::kCommandLag, static_cast<double>(lag_samples)};
}

Trip Supervisor::CheckStatus(std::uint32_t status, double y_m) const noexcept {
  const std::uint32_t bits = status & limits_.trip_status_bits;
  if (bits == 0) return {};
  if (bits & model::kStatusEndStop) return {TripReason::kEndStop, y_m};
  if (bits & model::kStatusSensorFault) return {TripReason::kBenchSensorFault, 0.0};
  return {TripReason::kBenchWatchdog, 0.0};
}

double Supervisor::PushedTravel(const model::Measurement& m, bool repeated_y,
                                double previous_t_s) noexcept {
  const auto& f = limits_.frozen_model;
  if (f.area_P_m2 <= 0.0 || f.max_mass_kg <= 0.0) return 0.0;
  const double force_N = f.area_P_m2 * m.p_P_Pa - f.area_N_m2 * m.p_N_Pa - f.external_force_N;
  const double accel = (std::abs(force_N) - f.max_friction_N) / f.max_mass_kg;
  const int sign = force_N > 0.0 ? 1 : -1;
  if (!repeated_y || !(accel > 0.0) || sign != push_sign_) {
    // A new run starts at the previous sample (the first of the repeated pair) when this one
    // repeats it under a push; else none.
    push_sign_ = repeated_y && accel > 0.0 ? sign : 0;
    push_since_s_ = previous_t_s;
    push_min_accel_ = accel;
    if (push_sign_ == 0) return 0.0;
  }
  push_min_accel_ = std::min(push_min_accel_, accel);
  const double T = m.t_s - push_since_s_;
  return push_min_accel_ * T * T / 8.0;
}

Trip Supervisor::Check(const model::Measurement& m, std::uint32_t gap, bool late,
                       double u_V) noexcept {
  // The loss window: gap - 1 samples lost, then this one received.
  for (std::uint32_t i = 1; i < gap && i <= 64; ++i) history_ = (history_ << 1) | 1u;
  history_ <<= 1;
  const bool gap_after_previous = gap > 1;
  consecutive_missing_ = 0;
  consecutive_late_ = late ? consecutive_late_ + 1 : 0;

  if (const Trip status = CheckStatus(m.status, m.y_m)) return status;
  if (!(std::isfinite(m.p_P_Pa) && std::isfinite(m.p_N_Pa) && std::isfinite(m.y_m) &&
        std::isfinite(m.v_m_s) && std::isfinite(m.t_s))) {
    return {TripReason::kNonFiniteSensor, 0.0};
  }
  const double p_low = std::min(m.p_P_Pa, m.p_N_Pa), p_high = std::max(m.p_P_Pa, m.p_N_Pa);
  if (p_low < limits_.min_pressure_Pa) return {TripReason::kPressureLow, p_low};
  if (p_high > limits_.max_pressure_Pa) return {TripReason::kPressureHigh, p_high};
  if (std::abs(m.y_m) > limits_.position_limit_m) return {TripReason::kPositionLimit, m.y_m};
  if (std::abs(m.v_m_s) > limits_.velocity_limit_m_s) return {TripReason::kVelocityLimit, m.v_m_s};

  // Frozen sensors: bit-for-bit repeats of consecutive samples (a gap restarts the count).
  if (has_previous_ && !gap_after_previous) {
    same_p_P_ = m.p_P_Pa == previous_.p_P_Pa ? same_p_P_ + 1 : 1;
    same_p_N_ = m.p_N_Pa == previous_.p_N_Pa ? same_p_N_ + 1 : 1;
    const bool moving = std::abs(u_V) >= limits_.frozen_motion_u_V;
    same_y_ = (m.y_m == previous_.y_m && moving) ? same_y_ + 1 : 1;
  } else {
    same_p_P_ = same_p_N_ = same_y_ = 1;
  }
  const bool repeated_y = has_previous_ && !gap_after_previous && m.y_m == previous_.y_m;
  const double pushed_travel_m = PushedTravel(m, repeated_y, previous_.t_s);
  previous_ = m;
  has_previous_ = true;
  if (std::min(same_p_P_, same_p_N_) >= limits_.frozen_acquisition_samples)
    return {TripReason::kFrozenSensors, m.p_P_Pa};
  if (same_p_P_ >= limits_.frozen_pressure_samples)
    return {TripReason::kFrozenPressure, m.p_P_Pa};
  if (same_p_N_ >= limits_.frozen_pressure_samples)
    return {TripReason::kFrozenPressure, m.p_N_Pa};
  if (same_y_ >= limits_.frozen_position_samples) return {TripReason::kFrozenPosition, m.y_m};
  if (pushed_travel_m > limits_.frozen_travel_m) return {TripReason::kPositionIgnoresForce, m.y_m};

  if (const Trip loss = CheckLoss()) return loss;
  if (consecutive_late_ >= limits_.max_consecutive_late)
    return {TripReason::kLateSamples, static_cast<double>(consecutive_late_)};
  return {};
}

}  // namespace pneumo::runtime
