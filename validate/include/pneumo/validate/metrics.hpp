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
  double saturated_fraction{};     // fraction of samples where the law clipped u
  std::size_t samples{};
};

// Errors are those of the true position (not the noisy measurement).
class MetricsAccumulator {
 public:
  // `steady_window_s`: the part of each hold, at its end, that counts as steady state.
  explicit MetricsAccumulator(const model::Trajectory& trajectory, double steady_window_s = 0.5);

  void Reset();
  void Add(double t_s, double y_m, double y_ref_m, double u_V, bool saturated);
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
  std::size_t count_{}, saturated_{};
};

}  // namespace pneumo::validate
