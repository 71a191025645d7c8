#include "dataset.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "signals.hpp"
#include "pneumo/model/errors.hpp"

namespace pneumo::identify::detail {
namespace {

// Savitzky-Golay windows in samples: short for pressures (their time constants near the dead
// volumes are a few samples), longer for the position, whose second derivative is needed.
constexpr int kPressureHalfWidth = 3;
constexpr int kPositionHalfWidth = 5;
constexpr int kOrder = 3;

// The unit a pressure read as `value_Pa` was likely written in, when it is not Pa: the first
// whose reading lands between half the exhaust and 1.5 x the supply, "" when none does.
std::string LikelyPressureUnit(double value_Pa, double exhaust_Pa, double supply_Pa) {
  const struct {
    const char* name;
    double Pa;
  } units[] = {{"kPa", 1e3}, {"bar", 1e5}, {"MPa", 1e6}};
  for (const auto& u : units)
    if (value_Pa * u.Pa >= 0.5 * exhaust_Pa && value_Pa * u.Pa <= 1.5 * supply_Pa) return u.name;
  return "";
}

}  // namespace

std::optional<LogProblem> CheckPressuresAboveExhaust(const model::RigLog& log, const std::string& name,
                                                     const model::Model& initial) {
  const double exhaust_Pa = log.exhaust_pressure_Pa.value_or(initial.exhaust_pressure_Pa);
  const double supply_Pa = log.supply_pressure_Pa.value_or(initial.supply_pressure_Pa);
  const double floor_Pa = 0.1 * exhaust_Pa;
  for (std::size_t i = 0; i < log.size(); ++i) {
    for (const auto& [column, values] : {std::pair{"p_P", &log.p_P_Pa}, std::pair{"p_N", &log.p_N_Pa}}) {
      const double p = (*values)[i];
      if (p >= floor_Pa) continue;
      const int line = log.first_data_line > 0 ? log.first_data_line + static_cast<int>(i) : 0;
      std::ostringstream out;
      out << model::Location(name, line, column) << ": " << p
          << " Pa (as read) is below a tenth of the exhaust pressure, " << exhaust_Pa << " Pa ("
          << (log.exhaust_pressure_Pa ? "the log's exhaust_pressure_Pa" : "the initial model's, the log gives none")
          << "): a chamber's absolute pressure never falls there. ";
      const std::string unit = LikelyPressureUnit(p, exhaust_Pa, supply_Pa);
      if (!unit.empty())
        out << "It reads as " << p << " " << unit << ": is the column's unit in the header right?";
      else
        out << "Is the column's unit in the header right, and the pressure absolute (not gauge)?";
      return LogProblem{false, out.str()};
    }
  }
  return std::nullopt;
}

std::shared_ptr<const model::RigLog> SpoolLog(const model::RigLog& log, double lag_s) {
  auto out = std::make_shared<model::RigLog>(log);
  double x = log.u_V.empty() ? 0.0 : log.u_V[0];
  for (std::size_t i = 0; i + 1 < log.size(); ++i) {
    const double u = log.u_V[i], h = log.t_s[i + 1] - log.t_s[i];
    if (!(h > 0.0)) continue;  // time that does not advance: ReadLog refuses such logs
    const double decay = std::exp(-h / lag_s);
    out->u_V[i] = u + (x - u) * (lag_s / h) * (1.0 - decay);
    x = u + (x - u) * decay;
  }
  return out;
}

PreparedLog Prepare(const NamedLog& named, const model::Model& initial,
                    const IdentifyOptions& options) {
  PreparedLog p;
  if (options.valve_lag_s > 0.0) p.spool_log = SpoolLog(named.log, options.valve_lag_s);
  if (FitsValveLag(options)) p.raw_u = named.log.u_V;
  const model::RigLog& log = p.spool_log ? *p.spool_log : named.log;
  p.name = named.name;
  p.log = &log;
  p.n = log.size();
  if (p.n < 2 * kPositionHalfWidth + 2) return p;
  p.sample_time_s = log.sample_time_s.value_or((log.t_s.back() - log.t_s.front()) / double(p.n - 1));
  const auto sp = LocalPolynomial(log.t_s, log.p_P_Pa, kPressureHalfWidth, kOrder);
  const auto sn = LocalPolynomial(log.t_s, log.p_N_Pa, kPressureHalfWidth, kOrder);
  const auto sy = LocalPolynomial(log.t_s, log.y_m, kPositionHalfWidth, kOrder);
  p.p_P = sp.value, p.dp_P = sp.d1, p.p_N = sn.value, p.dp_N = sn.d1;
  p.y = sy.value, p.v = sy.d1, p.a = sy.d2;
  p.sigma_p_Pa = std::max(0.5 * (NoiseSigma(log.p_P_Pa) + NoiseSigma(log.p_N_Pa)),
                          1e-5 * initial.supply_pressure_Pa);
  p.sigma_y_m = std::max(NoiseSigma(log.y_m), 1e-6 * initial.geometry.stroke_m);

  // The log's v is used only when it is not a lagged (filtered, backward-difference)
  // derivative: regress v_log - v_sg on a_sg; the slope is minus the lag.
  if (log.v_m_s.size() == p.n) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < p.n; ++i) {
      num += (log.v_m_s[i] - p.v[i]) * p.a[i];
      den += p.a[i] * p.a[i];
    }
    p.velocity_lag_s = den > 0.0 ? -num / den : 0.0;
    if (std::abs(p.velocity_lag_s) < 0.1 * p.sample_time_s) {
      p.measured_velocity_used = true;
      p.v = log.v_m_s;
      const auto sv = LocalPolynomial(log.t_s, log.v_m_s, kPositionHalfWidth, kOrder);
      p.a = sv.d1;
    }
  }
  p.sigma_v_m_s = std::max(NoiseSigma(p.v), 1e-6 * initial.geometry.stroke_m / p.sample_time_s);

  std::vector<double> speed(p.n);
  for (std::size_t i = 0; i < p.n; ++i) speed[i] = std::abs(p.v[i]);
  p.sliding_threshold_m_s =
      std::max(options.sliding_velocity_fraction * Quantile(speed, 0.95), 3.0 * p.sigma_v_m_s);
  const double th = p.sliding_threshold_m_s;
  const double half = 0.5 * initial.geometry.stroke_m;
  p.mode.assign(p.n - 1, IntervalMode::kSlow);
  for (std::size_t i = 0; i + 1 < p.n; ++i) {
    const bool inside = std::abs(log.y_m[i]) < half && std::abs(log.y_m[i + 1]) < half;
    if (!inside || th <= 0.0) continue;
    if (p.v[i] > th && p.v[i + 1] > th) p.mode[i] = IntervalMode::kForward;
    if (p.v[i] < -th && p.v[i + 1] < -th) p.mode[i] = IntervalMode::kBackward;
    if (p.mode[i] != IntervalMode::kSlow) ++p.sliding_intervals;
  }
  p.mass_prior_kg = log.mass_kg.value_or(initial.mechanics.mass_kg);
  const auto [pmin, pmax] = std::minmax_element(log.p_P_Pa.begin(), log.p_P_Pa.end());
  const auto [nmin, nmax] = std::minmax_element(log.p_N_Pa.begin(), log.p_N_Pa.end());
  p.p_P_min = *pmin, p.p_P_max = *pmax, p.p_N_min = *nmin, p.p_N_max = *nmax;
  return p;
}

std::optional<LogProblem> CheckLog(const PreparedLog& p, const model::Model& initial,
                                    bool need_motion) {
  std::ostringstream out;
  out << "log '" << p.name << "': ";
  if (p.n < 50) {
    out << "only " << p.n << " samples; at least 50 are needed";
    return LogProblem{false, out.str()};
  }
  const model::RigLog& log = *p.log;
  if (auto problem = CheckPressuresAboveExhaust(log, p.name, initial)) return problem;
  if (log.supply_pressure_Pa &&
      std::abs(*log.supply_pressure_Pa / initial.supply_pressure_Pa - 1.0) > 0.02) {
    out << "supply_pressure_Pa " << *log.supply_pressure_Pa << " differs from the initial model's "
        << initial.supply_pressure_Pa << " (the rig's supply is taken as measured)";
    return LogProblem{false, out.str()};
  }
  const auto [umin, umax] = std::minmax_element(log.u_V.begin(), log.u_V.end());
  if (*umax - *umin < 1e-3 * std::max(1.0, std::abs(*umax))) {
    out << "no excitation: u is constant (" << *umin
        << " V); the flow gains psi cannot be identified";
    return LogProblem{true, out.str()};
  }
  if (!need_motion) return std::nullopt;
  const auto [ymin, ymax] = std::minmax_element(log.y_m.begin(), log.y_m.end());
  const double range = *ymax - *ymin;
  if (range < 1e-3 * initial.geometry.stroke_m || p.sliding_intervals < 25) {
    out << "no motion: y spans " << range << " m and " << p.sliding_intervals
        << " sample intervals are sliding; mass, viscous and dry friction cannot be identified";
    return LogProblem{true, out.str()};
  }
  return std::nullopt;
}

}  // namespace pneumo::identify::detail
