// Tracking metrics of one closed-loop run, accumulated sample by sample without allocation.
#pragma once

#include <cstddef>
#include <vector>

#include "pneumo/model/trajectory.hpp"

namespace pneumo::validate {

struct Metrics {
  double max_error_moves_m{};      // max |y - y_ref| while the reference moves
  double max_error_m{};            // max |y - y_ref| over the whole run
  double steady_state_error_m{};   // worst hold's mean |y - y_ref| over its last 0.5 s
  double rms_error_m{};
  double du_rms_V{};               // RMS of u[k] - u[k-1]: chattering per sample
  double u_total_variation_V_per_s{};
  // Chattering of the motion: RMS of the carriage's velocity error v - v_ref high-passed at
  // vibration_highpass_Hz (2nd-order Butterworth at the sample rate), in m/s. The law switches u
  // by design (eq. 15 with the twisting v); the paper's chattering is the vibration it causes.
  double vibration_rms_m_s{};
  double saturated_fraction{};     // fraction of samples where the law clipped u
  // Time to reach 2-sliding: the first sample time from which the true sliding variable stays
  // in |s| <= sliding_band_m_s until the end of the run (0 when it never leaves the band; the
  // run's length, t_last + Ts, when the run ends outside the band).
  double time_to_2sliding_s{};
  double sliding_fraction{};       // fraction of samples with |s| <= sliding_band_m_s
  std::size_t samples{};
};

struct MetricsOptions {
  double steady_window_s{0.5};     // the part of each hold, at its end, that counts as steady
  double sliding_band_m_s{0.01};   // |s| below this counts as being on the sliding manifold
  // Lower edge of the vibration band (ISO 10816 measures from 10 Hz); the upper edge is the
  // Nyquist frequency of the sample rate.
  double vibration_highpass_Hz{10.0};
};

// Errors are those of the true position (not the noisy measurement).
class MetricsAccumulator {
 public:
  // `steady_window_s`: the part of each hold, at its end, that counts as steady state.
  explicit MetricsAccumulator(const model::Trajectory& trajectory, double steady_window_s = 0.5);
  MetricsAccumulator(const model::Trajectory& trajectory, const MetricsOptions& options);

  // Clears the run; `sample_time_s` sets the vibration filter (it must match Finish's).
  void Reset(double sample_time_s = 0.004);
  // `s` is the true sliding variable of eq. 12 (m/s); `dv_m_s` the true v - v_ref. The shorter
  // forms count them as 0.
  void Add(double t_s, double y_m, double y_ref_m, double u_V, bool saturated, double s,
           double dv_m_s);
  void Add(double t_s, double y_m, double y_ref_m, double u_V, bool saturated, double s) {
    Add(t_s, y_m, y_ref_m, u_V, saturated, s, 0.0);
  }
  void Add(double t_s, double y_m, double y_ref_m, double u_V, bool saturated) {
    Add(t_s, y_m, y_ref_m, u_V, saturated, 0.0, 0.0);
  }
  Metrics Finish(double sample_time_s) const;

 private:
  struct Window {
    double begin_s, end_s;
    double sum_abs_error{};
    std::size_t count{};
  };
  const model::Trajectory* trajectory_;
  std::vector<Window> windows_;
  double sum_sq_error_{}, sum_sq_du_{}, total_variation_{};
  double max_error_{}, max_error_moves_{};
  double previous_u_{};
  // Biquad high-pass: coefficients and the last two inputs and outputs.
  double hp_b0_{}, hp_b1_{}, hp_b2_{}, hp_a1_{}, hp_a2_{};
  double hp_x1_{}, hp_x2_{}, hp_y1_{}, hp_y2_{}, sum_sq_vibration_{};
  double vibration_highpass_Hz_{10.0};
  double sliding_band_m_s_{0.01};
  double last_outside_s_{-1.0};    // time of the latest sample with |s| > band (-1: none)
  std::size_t count_{}, saturated_{}, in_band_{};
};

}  // namespace pneumo::validate
