// Reference trajectories: fifth-order moves and holds, with derivatives up to the third.
//
// A move from y0 to y1 in T seconds follows y0 + D (10 tau^3 - 15 tau^4 + 6 tau^5), tau = t / T,
// D = y1 - y0: zero velocity and acceleration at both ends, peak velocity 15 D / (8 T) at tau = 1/2.
#pragma once

#include <string>
#include <vector>

namespace pneumo::model {

struct ReferencePoint {
  double y_m{};
  double dy_m_s{};
  double ddy_m_s2{};
  double dddy_m_s3{};
};

struct Segment {
  enum class Kind { kHold, kMove };
  Kind kind{Kind::kHold};
  double duration_s{};
  double to_m{};  // target of a move; ignored for a hold
};

class Trajectory {
 public:
  Trajectory() = default;
  // Throws std::invalid_argument for a non-positive duration or a non-finite value.
  Trajectory(double initial_position_m, std::vector<Segment> segments);

  // The reference at time t; before 0 it is the start, after the end the last position.
  ReferencePoint At(double t_s) const;
  double duration_s() const { return begin_s_.empty() ? 0.0 : begin_s_.back() + segments_.back().duration_s; }
  double initial_position_m() const { return initial_position_m_; }
  const std::vector<Segment>& segments() const { return segments_; }
  // Start time and start position of segment i.
  double begin_s(std::size_t i) const { return begin_s_[i]; }
  double start_m(std::size_t i) const { return start_m_[i]; }
  // Index of the segment active at t (the last one after the end).
  std::size_t SegmentAt(double t_s) const;

 private:
  double initial_position_m_{};
  std::vector<Segment> segments_;
  std::vector<double> begin_s_;
  std::vector<double> start_m_;
};

// True when `a` and `b` are the same reference: the same initial position, and segment by
// segment the same kind, duration and (for a move) target, each within `tolerance` (seconds or
// metres). How a file spelled them does not matter; a hold's unused target is ignored.
bool SameSegments(const Trajectory& a, const Trajectory& b, double tolerance = 1e-6);

// Throws FormatError "NAME: /segments/3/move_to_m: 0.4 m is outside STROKE_SOURCE, [lo, hi] m"
// unless the start and every target of `t` lie in [lower_m, upper_m] (a quintic move does not
// overshoot its ends, so the whole reference then does). `name` is the trajectory's file (or
// "gains.json: /validation/trajectory").
void CheckWithinStroke(const Trajectory& t, const std::string& name, double lower_m,
                       double upper_m, const std::string& stroke_source);
// The same for a model's stroke: y in [-stroke/2, +stroke/2] (formats.md).
void CheckWithinStroke(const Trajectory& t, const std::string& name, double stroke_m,
                       const std::string& stroke_source);

// The paper's section II-E: 50 % of the stroke about the centre at a peak of 0.6 m/s,
// -stroke/4 -> +stroke/4 and back, with holds of `hold_s` before, between and after.
Trajectory PaperTrajectory(double stroke_m = 0.5, double peak_velocity_m_s = 0.6,
                           double hold_s = 1.0);

}  // namespace pneumo::model
