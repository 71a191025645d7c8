#include "pneumo/validate/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace pneumo::validate {

MetricsAccumulator::MetricsAccumulator(const model::Trajectory& trajectory, double steady_window_s)
    : MetricsAccumulator(trajectory, MetricsOptions{.steady_window_s = steady_window_s}) {}

MetricsAccumulator::MetricsAccumulator(const model::Trajectory& trajectory,
                                       const MetricsOptions& options)
    : trajectory_(&trajectory),
      vibration_highpass_Hz_(options.vibration_highpass_Hz),
      sliding_band_m_s_(options.sliding_band_m_s) {
  const double steady_window_s = options.steady_window_s;
  const auto& segments = trajectory.segments();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].kind != model::Segment::Kind::kHold) continue;
    const double end = trajectory.begin_s(i) + segments[i].duration_s;
    windows_.push_back({std::max(trajectory.begin_s(i), end - steady_window_s), end});
  }
  Reset();
}

void MetricsAccumulator::Reset(double sample_time_s) {
  // Butterworth high-pass by the bilinear transform, prewarped so that the -3 dB point is exact.
  const double K = std::tan(M_PI * std::min(vibration_highpass_Hz_ * sample_time_s, 0.49));
  const double norm = 1.0 / (1.0 + M_SQRT2 * K + K * K);
  hp_b0_ = norm, hp_b1_ = -2.0 * norm, hp_b2_ = norm;
  hp_a1_ = 2.0 * (K * K - 1.0) * norm;
  hp_a2_ = (1.0 - M_SQRT2 * K + K * K) * norm;
  hp_x1_ = hp_x2_ = hp_y1_ = hp_y2_ = sum_sq_vibration_ = 0.0;
  for (Window& w : windows_) w.sum_abs_error = 0.0, w.count = 0;
  sum_sq_error_ = sum_sq_du_ = total_variation_ = max_error_ = max_error_moves_ = 0.0;
  previous_u_ = 0.0;
  last_outside_s_ = -1.0;
  count_ = saturated_ = in_band_ = 0;
}

void MetricsAccumulator::Add(double t_s, double y_m, double y_ref_m, double u_V, bool saturated,
                             double s, double dv_m_s) {
  const double hp = hp_b0_ * dv_m_s + hp_b1_ * hp_x1_ + hp_b2_ * hp_x2_ - hp_a1_ * hp_y1_ -
                    hp_a2_ * hp_y2_;
  hp_x2_ = hp_x1_, hp_x1_ = dv_m_s, hp_y2_ = hp_y1_, hp_y1_ = hp;
  sum_sq_vibration_ += hp * hp;
  if (std::abs(s) <= sliding_band_m_s_) {
    ++in_band_;
  } else {
    last_outside_s_ = t_s;
  }
  const double e = std::abs(y_m - y_ref_m);
  max_error_ = std::max(max_error_, e);
  const std::size_t segment = trajectory_->SegmentAt(t_s);
  if (trajectory_->segments()[segment].kind == model::Segment::Kind::kMove &&
      t_s < trajectory_->duration_s())
    max_error_moves_ = std::max(max_error_moves_, e);
  for (Window& w : windows_)
    if (t_s >= w.begin_s && t_s < w.end_s) w.sum_abs_error += e, ++w.count;
  sum_sq_error_ += e * e;
  if (count_ > 0) {
    const double du = u_V - previous_u_;
    sum_sq_du_ += du * du;
    total_variation_ += std::abs(du);
  }
  previous_u_ = u_V;
  saturated_ += saturated ? 1 : 0;
  ++count_;
}

Metrics MetricsAccumulator::Finish(double sample_time_s) const {
  Metrics m;
  m.samples = count_;
  if (count_ == 0) return m;
  const double n = static_cast<double>(count_);
  m.max_error_m = max_error_;
  m.max_error_moves_m = max_error_moves_;
  for (const Window& w : windows_)
    if (w.count > 0)
      m.steady_state_error_m = std::max(m.steady_state_error_m, w.sum_abs_error / static_cast<double>(w.count));
  m.rms_error_m = std::sqrt(sum_sq_error_ / n);
  m.vibration_rms_m_s = std::sqrt(sum_sq_vibration_ / n);
  if (count_ > 1) {
    m.du_rms_V = std::sqrt(sum_sq_du_ / (n - 1.0));
    m.u_total_variation_V_per_s = total_variation_ / ((n - 1.0) * sample_time_s);
  }
  m.saturated_fraction = static_cast<double>(saturated_) / n;
  m.sliding_fraction = static_cast<double>(in_band_) / n;
  // The band is reached at the sample after the last one outside it.
  m.time_to_2sliding_s = last_outside_s_ < 0.0 ? 0.0 : last_outside_s_ + sample_time_s;
  return m;
}

}  // namespace pneumo::validate
