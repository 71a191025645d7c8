// Residuals and Jacobian of one multiple-shooting segment by forward sensitivities (private).
//
// The same model and RK4 steps as SegmentCost, on doubles: each RK4 stage propagates
// d x / d theta through the few nonzero partials of eq. 1-4, where autodiff would push every
// product of the step through full-width jets. SegmentCost stays the reference (and is used for
// the plain residuals of the scale estimates).
#pragma once

#include <memory>
#include <vector>

#include <ceres/cost_function.h>

#include "shooting_cost.hpp"

namespace pneumo::identify::detail {

class SegmentJacobianCost final : public ceres::CostFunction {
 public:
  // `sizes`: the parameter block sizes in SegmentCost's block order. Takes ownership of `f`, as
  // Ceres' autodiff cost functions do of their functors.
  SegmentJacobianCost(const SegmentCost* f, const std::vector<int>& sizes);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<const SegmentCost> f_;
};

}  // namespace pneumo::identify::detail
