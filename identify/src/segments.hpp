// Multiple-shooting segments over the logs' sample intervals (private).
#pragma once

#include <vector>

#include "dataset.hpp"

namespace pneumo::identify::detail {

// Samples first .. first + intervals - 1 are measured by this segment (and first + intervals
// too when it is the last of its log); its end state at first + intervals meets the next
// segment's start (`next`, -1 for none). Sliding segments carry the 4-state model, slow ones the
// two pressures.
struct Segment {
  std::size_t log{};
  int first{};
  int intervals{};
  IntervalMode mode{IntervalMode::kSlow};
  bool measure_last{};
  int next{-1};
  bool sliding() const { return mode != IntervalMode::kSlow; }
  int state_size() const { return sliding() ? 4 : 2; }
};

// Runs of one mode, cut into about equal pieces of at most `length_s`.
std::vector<Segment> MakeSegments(const std::vector<PreparedLog>& logs, double length_s);

}  // namespace pneumo::identify::detail
