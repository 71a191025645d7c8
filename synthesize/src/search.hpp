// Private: maximizing a function over a union of boxes from both sides.
//  - Maximize: best-first interval branch and bound (the certified upper side). Boxes are bisected
//    along their widest active dimension relative to the domain's extent; a box whose upper bound
//    cannot beat the best value found is pruned; every new box's midpoint is evaluated, which
//    raises the lower side as the search proceeds. Threads share the best value.
//  - GlobalMaximize: NLopt GN_DIRECT_L on each box, then LN_BOBYQA from the best (the lower side).
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include "quantities.hpp"

namespace pneumo::synthesize::detail {

using PointBox = std::array<std::array<double, 2>, kDims>;  // [lo, hi] per dimension

struct MaximizeProblem {
  std::function<double(const Vars<Interval>&)> upper;  // rigorous upper bound over a box
  std::function<double(const Vars<double>&)> value;    // the value at a point
};

struct MaximizeOptions {
  double tolerance{0.05};
  std::size_t max_boxes{2'000'000};
  int threads{2};
};

struct MaximizeResult {
  double upper{std::numeric_limits<double>::infinity()};
  double lower{-std::numeric_limits<double>::infinity()};
  Vars<double> argmax{};
  bool converged{};
  std::size_t boxes{};
};

Vars<Interval> ToIntervals(const PointBox& box);
Vars<double> Midpoint(const PointBox& box);

// `start` (value and point) seeds the lower side, e.g. with the global search's result.
MaximizeResult Maximize(const MaximizeProblem& problem, const std::vector<PointBox>& boxes,
                        const MaximizeOptions& options, const MaximizeResult& start = {});

MaximizeResult GlobalMaximize(const std::function<double(const Vars<double>&)>& value,
                              const std::vector<PointBox>& boxes, int evaluations_per_box);

}  // namespace pneumo::synthesize::detail
