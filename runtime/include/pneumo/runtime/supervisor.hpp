// The safety supervisor: checks every sample (and every missing one) against plain limits and
// says when to stop. On a trip the loop sends u = 0 with the stop flag, stops, and reports the
// reason (in the log metadata and on exit).
//
// What trips (the sample at which it is declared):
//   - a bench status bit: end stop touched (0), sensor fault (1), the bench's watchdog (2);
//   - a non-finite sensor value (in-process), or a datagram dropped for one (UDP);
//   - a pressure outside [exhaust - margin, supply + margin], |y| beyond the soft limit (inside
//     the end stops), |v| beyond the velocity limit;
//   - frozen sensors: p_P and p_N both bit-for-bit identical over `frozen_acquisition_samples`
//     consecutive samples (a frozen acquisition: trips at the 2nd repeated sample); one pressure
//     identical over `frozen_pressure_samples`; y identical over `frozen_position_samples` while
//     the law commands |u| >= frozen_motion_u_V (a stuck carriage at small u is normal). With
//     the virtual rig's 1 kPa noise and 15 Pa ADC step two readings repeat with probability
//     ~0.4 %, so one channel repeating 3 times in a row happens every ~50000 samples: hence 6
//     for a single channel, 3 when both repeat together; and y repeating while the pressures say
//     the carriage must have moved (frozen_model, below: within a few samples of a hard push);
//   - `max_consecutive_missing` samples in a row missing (the bench's own watchdog nulls the
//     valves after the same count), or more than `max_missing_in_window` of the last
//     `loss_window_samples` samples missing (a link that is losing too much);
//   - a seq that runs ahead of the clock (more steps than periods elapsed + seq_jump_slack_samples):
//     reported as the jump it is, the sample not used;
//   - a command lag n - 1 - applied_seq above max_command_lag_samples (when the bench fills it);
//   - `max_consecutive_late` (25, i.e. 100 ms at 4 ms) samples in a row arriving later than
//     late_tolerance after their expected time: the bench or the host no longer keeps real time.
// What rides through: one or two missing samples in a row, late samples (fewer than 25 in a row) — the bench keeps the
// last command for that period, the law resumes with the next sample (its ds then spans the gap);
// a saturated command (the law clips to u_max); B0 <= 0 outside the model's domain (the law puts
// the valves to null for that sample).
#pragma once

#include <cstdint>

#include "pneumo/model/measurement.hpp"
#include "pneumo/model/params.hpp"

namespace pneumo::runtime {

struct SafetyLimits {
  double position_limit_m{0.23};       // |y| <= this
  double min_pressure_Pa{0.7e5};
  double max_pressure_Pa{7.3e5};
  double velocity_limit_m_s{1.5};
  int frozen_acquisition_samples{3};
  int frozen_pressure_samples{6};
  int frozen_position_samples{25};
  double frozen_motion_u_V{2.0};
  // The model's view of a frozen position (0 areas: off). While y repeats, the pressures' net
  // force beyond the largest friction accelerates even the heaviest carriage by at least
  // a = (|S_P p_P - S_N p_N - F_ext| - max_friction_N) / max_mass_kg, so over T it must have
  // moved by a T^2 / 8 whatever its velocity was (the least a parabola spans): beyond
  // frozen_travel_m it is the sensor that is stuck.
  struct {
    double area_P_m2{}, area_N_m2{}, external_force_N{}, max_mass_kg{}, max_friction_N{};
  } frozen_model;
  double frozen_travel_m{5e-5};  // ~6 LSB of a 16-bit sensor over 0.5 m, 10 sigma of its noise
  int max_consecutive_missing{3};
  int loss_window_samples{50};         // at most 64
  int max_missing_in_window{5};
  int max_consecutive_late{25};
  double late_tolerance_fraction{0.5};  // of the sample time
  // seq may advance by at most the periods elapsed since the previous sample plus this: a larger
  // jump is a bench (or a link) gone wrong, not lost samples, and is not used as a sample.
  int seq_jump_slack_samples{8};
  // formats.md's lag n - 1 - applied_seq beyond this: commands take effect too late to control.
  int max_command_lag_samples{2};
  std::uint32_t trip_status_bits{model::kStatusEndStop | model::kStatusSensorFault |
                                 model::kStatusWatchdog};
};

// Defaults from the model: soft position limit 20 mm (or 5 % of the stroke, whichever is more)
// inside the end stops, pressures within 0.3 bar of [exhaust, supply], velocity 1.5 m/s; the
// frozen-position model with twice the mass and 1.9 times the dry friction plus 20 N (Table I's
// bounds, and static friction above the Coulomb level).
SafetyLimits DefaultSafetyLimits(const model::Model& model);

enum class TripReason : std::uint8_t {
  kNone,
  kEndStop,
  kBenchSensorFault,
  kBenchWatchdog,
  kNonFiniteSensor,
  kPressureLow,
  kPressureHigh,
  kPositionLimit,
  kVelocityLimit,
  kFrozenSensors,
  kFrozenPressure,
  kFrozenPosition,
  kPositionIgnoresForce,
  kMissingSamples,
  kLinkLoss,
  kLateSamples,
  kBenchClosed,
  kLoggerOverrun,
  kSeqJump,
  kCommandLag,
};
// Whether the controller brakes (holds with the law, then stops) after this trip: only when the
// sensors the law needs, v and both pressures, are still to be trusted and commands still
// reach the bench in time. Everything else stops at once.
constexpr bool BrakesAfter(TripReason reason) noexcept {
  return reason == TripReason::kPositionLimit || reason == TripReason::kVelocityLimit ||
         reason == TripReason::kFrozenPosition || reason == TripReason::kPositionIgnoresForce ||
         reason == TripReason::kLoggerOverrun;
}
// A sentence naming the limit, e.g. "pressure below the limit". Static storage.
const char* Describe(TripReason reason) noexcept;

struct Trip {
  TripReason reason{TripReason::kNone};
  double value{};  // the offending value (Pa, m, m/s, count), 0 when none
  std::uint32_t seq_from{}, seq_to{};  // kSeqJump: the last seq used and the one that jumped
  explicit operator bool() const { return reason != TripReason::kNone; }
};

// Stateful (consecutive counts, the loss window), allocation-free, noexcept.
class Supervisor {
 public:
  explicit Supervisor(const SafetyLimits& limits);

  void Reset();
  // A sample arrived; `gap` = seq - previous seq (1 normally, larger after lost samples, 1 for
  // the first), `late` when it came after its expected time + tolerance, `u_V` the command the
  // law just computed for it.
  [[nodiscard]] Trip Check(const model::Measurement& m, std::uint32_t gap, bool late,
                           double u_V) noexcept;
  // No sample before the deadline: one more missing in a row.
  [[nodiscard]] Trip Missing() noexcept;
  // A sample `gap` seq steps after the previous one, `elapsed_periods` sample periods after it
  // arrived: kSeqJump when seq ran ahead of the clock by more than seq_jump_slack_samples.
  [[nodiscard]] Trip CheckSeqJump(std::uint32_t previous_seq, std::uint32_t seq,
                                  std::uint32_t gap, std::int64_t elapsed_periods) const noexcept;
  // The lag of the command applied (n - 1 - applied_seq, known): kCommandLag beyond the budget.
  [[nodiscard]] Trip CheckLag(std::uint32_t lag_samples) const noexcept;
  // Status bits alone (of a measurement that came too late to be used): a trip when they are
  // among trip_status_bits.
  [[nodiscard]] Trip CheckStatus(std::uint32_t status, double y_m) const noexcept;

  const SafetyLimits& limits() const { return limits_; }

 private:
  Trip CheckLoss() noexcept;
  // The least travel the pressures imply over the current run of repeated y (0: none).
  double PushedTravel(const model::Measurement& m, bool repeated_y, double previous_t_s) noexcept;

  SafetyLimits limits_;
  bool has_previous_{};
  model::Measurement previous_;
  int same_p_P_{}, same_p_N_{}, same_y_{};
  // The run of repeated y under a push of one sign: when it began, the least acceleration.
  double push_since_s_{}, push_min_accel_{};
  int push_sign_{};
  int consecutive_missing_{};
  int consecutive_late_{};
  std::uint64_t history_{};  // bit i: the sample i periods ago was missing
};

}  // namespace pneumo::runtime
