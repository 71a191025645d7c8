// A log made ready for fitting: smoothed signals and derivatives, the velocity to trust, noise
// levels, and each sample interval's mode (private).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pneumo/identify/identify.hpp"

namespace pneumo::identify::detail {

// The valves' lag is a parameter of the output-error fit when estimated jointly, within
// [0, kLargestValveLagS] (fitted in ms).
constexpr double kLargestValveLagS = 0.020;
inline bool FitsValveLag(const IdentifyOptions& o) {
  return o.estimate_valve_lag && o.valve_lag_estimate == ValveLagEstimate::kJoint;
}

// Mode of the interval [t_i, t_{i+1}]: sliding in +y / -y, or "slow" (stuck, reversing,
// creeping, at an end stop), where only the pressure equations are fitted.
enum class IntervalMode : signed char { kSlow = 0, kForward = 1, kBackward = -1 };

struct PreparedLog {
  std::string name;
  const model::RigLog* log{};  // the named log's, or spool_log's
  // The log with u replaced by the spool's mean position over each interval (valve_lag_s > 0).
  std::shared_ptr<const model::RigLog> spool_log;
  // The log's own u, for a lag fitted in the output error (FitsValveLag).
  std::vector<double> raw_u;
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

// y and v at theta in [0, 1] of the interval from sample i to i + 1, for the pressure equations
// driven by the measurements: the cubic Hermite of y with the slopes v, and its derivative. So
// v = dy/dt inside the interval, and a velocity that bends within it (stick-slip, reversals) is
// followed to third order, where linear interpolation of v would miss its curvature.
struct DrivenMotion {
  double y_m{}, v_m_s{};
};
inline DrivenMotion DrivenMotionAt(const PreparedLog& log, std::size_t i, double theta) {
  const double h = log.log->t_s[i + 1] - log.log->t_s[i];
  const double y0 = log.log->y_m[i], y1 = log.log->y_m[i + 1];
  const double m0 = h * log.v[i], m1 = h * log.v[i + 1];
  const double t = theta, t2 = t * t, t3 = t2 * t;
  const double y = (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (3 * t2 - 2 * t3) * y1 +
                   (t3 - t2) * m1;
  const double dy = (6 * t2 - 6 * t) * (y0 - y1) + (3 * t2 - 4 * t + 1) * m0 + (3 * t2 - 2 * t) * m1;
  return {y, dy / h};
}

// `sub` RK4 steps of hs across one sample interval; `rate(x, theta)` takes the position theta in
// [0, 1] of the interval, so that it can follow the driven motion above.
template <class X, class Rate>
X Rk4AcrossInterval(X x, int sub, double hs, const Rate& rate) {
  for (int q = 0; q < sub; ++q) {
    const double t0 = double(q) / sub, tm = (q + 0.5) / sub, t1 = double(q + 1) / sub;
    const auto k1 = rate(x, t0);
    const auto k2 = rate(x + (0.5 * hs) * k1, tm);
    const auto k3 = rate(x + (0.5 * hs) * k2, tm);
    const auto k4 = rate(x + hs * k3, t1);
    x = x + (hs / 6.0) * (k1 + (2.0 * k2) + (2.0 * k3) + k4);
  }
  return x;
}

// The log with each interval's u replaced by the spool's mean position over it: u held over
// [t_i, t_i+1] (zero-order hold) moves the spool by dx/dt = (u - x) / lag from x(t_0) = u_0, and
// that mean is u_i + (x_i - u_i) (lag / h) (1 - e^(-h/lag)). The last sample's u is kept.
std::shared_ptr<const model::RigLog> SpoolLog(const model::RigLog& log, double lag_s);

PreparedLog Prepare(const NamedLog& log, const model::Model& initial,
                    const IdentifyOptions& options);

struct LogProblem {
  bool excitation{};  // true: lack of excitation; false: invalid input
  std::string message;
};
// A chamber pressure below a tenth of the exhaust pressure (the log's exhaust_pressure_Pa, else
// the initial model's) is no absolute pressure in Pa: a value in kPa or bar under a [Pa] header,
// or a gauge pressure. The problem names the file, line and column, the value and the unit it
// likely is; nullopt when every pressure is above. (The reader refuses only p <= 0, formats.md.)
std::optional<LogProblem> CheckPressuresAboveExhaust(const model::RigLog& log, const std::string& name,
                                                     const model::Model& initial);
// Why the log cannot be used, nullopt when it can (CheckPressuresAboveExhaust among the checks). `need_motion`: mass and friction must be
// identifiable from it.
std::optional<LogProblem> CheckLog(const PreparedLog& log, const model::Model& initial,
                                    bool need_motion);

}  // namespace pneumo::identify::detail
