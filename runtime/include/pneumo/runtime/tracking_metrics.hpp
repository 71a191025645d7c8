// Tracking metrics of one run on a bench, from the measured position (the bench gives no
// truth): the simple versions of validate's metrics, so that runtime needs only model.
#pragma once

#include <span>

#include "pneumo/model/trajectory.hpp"

namespace pneumo::runtime {

struct TrackingMetrics {
  double max_error_m{};            // max |y - y_ref| over the run
  double max_error_moves_m{};      // max |y - y_ref| while the reference moves
  double rms_error_m{};
  double steady_state_error_m{};   // worst hold's mean |y - y_ref| over its last `window` s
  std::size_t samples{};
};

// `t_s`, `y_m`, `y_ref_m` of equal length; holds shorter than the window count whole.
TrackingMetrics ComputeTrackingMetrics(const model::Trajectory& trajectory,
                                       std::span<const double> t_s, std::span<const double> y_m,
                                       std::span<const double> y_ref_m,
                                       double steady_window_s = 0.5);

}  // namespace pneumo::runtime
