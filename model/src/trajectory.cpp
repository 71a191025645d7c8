#include "pneumo/model/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "pneumo/model/errors.hpp"

namespace pneumo::model {

Trajectory::Trajectory(double initial_position_m, std::vector<Segment> segments)
    : initial_position_m_(initial_position_m), segments_(std::move(segments)) {
  if (!std::isfinite(initial_position_m_))
    throw std::invalid_argument("trajectory: initial position is not finite");
  if (segments_.empty()) throw std::invalid_argument("trajectory: no segments");
  double t = 0.0;
  double y = initial_position_m_;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (!(std::isfinite(s.duration_s) && s.duration_s > 0.0))
      throw std::invalid_argument("trajectory: segment " + std::to_string(i) +
                                  ": duration must be a positive number of seconds");
    if (s.kind == Segment::Kind::kMove && !std::isfinite(s.to_m))
      throw std::invalid_argument("trajectory: segment " + std::to_string(i) +
                                  ": target is not finite");
    begin_s_.push_back(t);
    start_m_.push_back(y);
    t += s.duration_s;
    if (s.kind == Segment::Kind::kMove) y = s.to_m;
  }
}

std::size_t Trajectory::SegmentAt(double t_s) const {
  // Last segment whose begin is <= t.
  const auto it = std::upper_bound(begin_s_.begin(), begin_s_.end(), t_s);
  return it == begin_s_.begin() ? 0 : static_cast<std::size_t>(it - begin_s_.begin()) - 1;
}

ReferencePoint Trajectory::At(double t_s) const {
  if (segments_.empty()) return {};
  const std::size_t i = SegmentAt(t_s);
  const Segment& s = segments_[i];
  const double y0 = start_m_[i];
  if (s.kind == Segment::Kind::kHold) return {y0, 0.0, 0.0, 0.0};
  const double T = s.duration_s;
  const double tau = std::clamp((t_s - begin_s_[i]) / T, 0.0, 1.0);
  const double D = s.to_m - y0;
  const double t2 = tau * tau, t3 = t2 * tau;
  // y = y0 + D (10 tau^3 - 15 tau^4 + 6 tau^5) and its time derivatives.
  ReferencePoint r;
  r.y_m = y0 + D * t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  r.dy_m_s = D / T * t2 * (30.0 - 60.0 * tau + 30.0 * t2);
  r.ddy_m_s2 = D / (T * T) * tau * (60.0 - 180.0 * tau + 120.0 * t2);
  r.dddy_m_s3 = D / (T * T * T) * (60.0 - 360.0 * tau + 360.0 * t2);
  if (t_s >= begin_s_[i] + T) r = {s.to_m, 0.0, 0.0, 0.0};  // after the end of the last move
  return r;
}

bool SameSegments(const Trajectory& a, const Trajectory& b, double tolerance) {
  const auto close = [&](double x, double y) { return std::abs(x - y) <= tolerance; };
  if (!close(a.initial_position_m(), b.initial_position_m())) return false;
  if (a.segments().size() != b.segments().size()) return false;
  for (std::size_t i = 0; i < a.segments().size(); ++i) {
    const Segment& s = a.segments()[i];
    const Segment& t = b.segments()[i];
    if (s.kind != t.kind || !close(s.duration_s, t.duration_s)) return false;
    if (s.kind == Segment::Kind::kMove && !close(s.to_m, t.to_m)) return false;
  }
  return true;
}

void CheckWithinStroke(const Trajectory& t, const std::string& name, double lower_m,
                       double upper_m, const std::string& stroke_source) {
  const auto check = [&](double y, const std::string& pointer) {
    if (y >= lower_m && y <= upper_m) return;
    char value[32], range[80];
    std::snprintf(value, sizeof value, "%.6g m", y);
    std::snprintf(range, sizeof range, "[%.6g, %.6g] m", lower_m, upper_m);
    throw FormatError(name + ": " + pointer + ": " + value + " is outside " + stroke_source +
                      ", " + range);
  };
  check(t.initial_position_m(), "/initial_position_m");
  for (std::size_t i = 0; i < t.segments().size(); ++i)
    if (t.segments()[i].kind == Segment::Kind::kMove)
      check(t.segments()[i].to_m, "/segments/" + std::to_string(i) + "/move_to_m");
}

void CheckWithinStroke(const Trajectory& t, const std::string& name, double stroke_m,
                       const std::string& stroke_source) {
  CheckWithinStroke(t, name, -0.5 * stroke_m, 0.5 * stroke_m, stroke_source);
}

Trajectory PaperTrajectory(double stroke_m, double peak_velocity_m_s, double hold_s) {
  const double amplitude = 0.5 * stroke_m;                          // 50 % of the stroke
  const double move_s = 15.0 * amplitude / (8.0 * peak_velocity_m_s);  // quintic peak 15D/(8T)
  const double low = -0.25 * stroke_m, high = 0.25 * stroke_m;
  using K = Segment::Kind;
  return Trajectory(low, {{K::kHold, hold_s, 0.0},
                          {K::kMove, move_s, high},
                          {K::kHold, hold_s, 0.0},
                          {K::kMove, move_s, low},
                          {K::kHold, hold_s, 0.0}});
}

}  // namespace pneumo::model
