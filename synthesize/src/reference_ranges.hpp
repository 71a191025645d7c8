// Private: ranges of the reference and its derivatives over a time window.
#pragma once

#include "pneumo/model/trajectory.hpp"
#include "pneumo/synthesize/domain.hpp"

namespace pneumo::synthesize::detail {

struct ReferenceRanges {
  Range y, dy, ddy, dddy;
};

// Sampled every 0.5 ms (and at both ends), each range then widened by 1 % of its largest
// magnitude plus a small floor, so that the extremes between samples are inside.
ReferenceRanges RangesOf(const model::Trajectory& trajectory, double t0_s, double t1_s);

}  // namespace pneumo::synthesize::detail
