// A log made ready for fitting: smoothed signals and derivatives, the velocity to trust, noise
// levels, and each sample interval's mode (private).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pneumo/identify/identify.hpp"

namespace pneumo::identify::detail {

// Mode of the interval [t_i, t_{i+1}]: sliding in +y / -y, or "slow" (stuck, reversing,
// creeping, at an end stop), where only the pressure equations are fitted.
enum class IntervalMode : signed char { kSlow = 0, kForward = 1, kBackward = -1 };

struct PreparedLog {
  std::string name;
  const model::RigLog* log{};
  std::size_t n{};
  double sample_time_s{};
  std::vector<double> p_P, p_N;      // smoothed pressures [Pa]
  std::vector<double> dp_P, dp_N;    // their derivatives [Pa/s]
  std::vector<double> y, v, a;       // smoothed position, the velocity used, acceleration
  bool measured_velocity_used{};     // the log's v column (it is not a lagged derivative)
  double velocity_lag_s{};           // estimated lag of the log's v column (0 without one)
  double sigma_p_Pa{}, sigma_y_m{}, sigma_v_m_s{};  // measurement noise estimates
  double sliding_threshold_m_s{};
  std::vector<IntervalMode> mode;    // n - 1 intervals
  std::size_t sliding_intervals{};
  double mass_prior_kg{};
  double p_P_min{}, p_P_max{}, p_N_min{}, p_N_max{};
};

PreparedLog Prepare(const NamedLog& log, const model::Model& initial,
                    const IdentifyOptions& options);

struct LogProblem {
  bool excitation{};  // true: lack of excitation; false: invalid input
  std::string message;
};
// Why the log cannot be used, nullopt when it can. `need_motion`: mass and friction must be
// identifiable from it.
std::optional<LogProblem> CheckLog(const PreparedLog& log, const model::Model& initial,
                                    bool need_motion);

}  // namespace pneumo::identify::detail
