#include "pneumo/runtime/tracking_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pneumo::runtime {

TrackingMetrics ComputeTrackingMetrics(const model::Trajectory& trajectory,
                                       std::span<const double> t_s, std::span<const double> y_m,
                                       std::span<const double> y_ref_m, double steady_window_s) {
  TrackingMetrics m;
  const std::size_t n = std::min({t_s.size(), y_m.size(), y_ref_m.size()});
  m.samples = n;
  if (n == 0) return m;
  // One window per hold: its last steady_window_s.
  struct Window {
    double begin_s, end_s, sum{};
    std::size_t count{};
  };
  std::vector<Window> windows;
  for (std::size_t i = 0; i < trajectory.segments().size(); ++i) {
    const model::Segment& seg = trajectory.segments()[i];
    if (seg.kind != model::Segment::Kind::kHold) continue;
    const double end = trajectory.begin_s(i) + seg.duration_s;
    windows.push_back({std::max(trajectory.begin_s(i), end - steady_window_s), end});
  }
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = std::abs(y_m[k] - y_ref_m[k]);
    m.max_error_m = std::max(m.max_error_m, e);
    sum_sq += e * e;
    const std::size_t seg = trajectory.SegmentAt(t_s[k]);
    if (trajectory.segments()[seg].kind == model::Segment::Kind::kMove)
      m.max_error_moves_m = std::max(m.max_error_moves_m, e);
    for (Window& w : windows) {
      if (t_s[k] >= w.begin_s && t_s[k] <= w.end_s) {
        w.sum += e;
        ++w.count;
      }
    }
  }
  m.rms_error_m = std::sqrt(sum_sq / static_cast<double>(n));
  for (const Window& w : windows) {
    if (w.count > 0) m.steady_state_error_m = std::max(m.steady_state_error_m, w.sum / static_cast<double>(w.count));
  }
  return m;
}

}  // namespace pneumo::runtime
