// The state of an OutputErrorFit (private to output_error.cpp and statistics.cpp).
#pragma once

#include <ceres/ceres.h>

#include "output_error.hpp"
#include "segments.hpp"
#include "shooting_cost.hpp"

namespace pneumo::identify::detail {

struct OutputErrorFit::Impl {
  const std::vector<PreparedLog>* logs{};
  model::Model initial;
  Scaling scaling;
  IdentifyOptions options;
  Parameters params;
  std::vector<Segment> segments;
  std::vector<std::vector<double>> states;
  std::vector<ChannelScales> scales;  // per log
  std::vector<ChannelScales> noise;   // per log, the floor of scales
  std::vector<const SegmentCost*> segment_costs;
  std::vector<std::vector<unsigned char>> substeps;  // per log and sample interval
  ceres::Problem problem;

  // Shared parameter blocks in ParameterNames order (constant ones left out).
  std::vector<double*> SharedBlocks();
  std::vector<int> SharedSizes() const;
};

}  // namespace pneumo::identify::detail
