// Private: the pieces of bounds.cpp that the gain search also needs.
#pragma once

#include <vector>

#include "pneumo/synthesize/bounds.hpp"
#include "search.hpp"

namespace pneumo::synthesize::detail {

// The search boxes of a domain for one lambda (R = dddy_ref + lambda ddy_ref) and box fraction.
std::vector<PointBox> SearchBoxes(const model::Model& nominal, const model::UncertaintyBox& box,
                                  double fraction, const Domain& domain, double lambda_per_s);

// The interval constants, with polynomial tables over the domain's pressure range.
Constants<Interval> IntervalConstants(const model::Model& m, const model::UncertaintyBox& box,
                                      double fraction, const Domain& domain);

// Witness at a search point: which domain box, and r2, r3 with r3 + lambda r2 = R.
Witness WitnessAt(const Domain& domain, const Vars<double>& x, double lambda_per_s);

// Independent point evaluation of eq. 14-16 at a witness (model::CoefficientsOf on the perturbed
// model, model::NominalDriftAndGain for A0, B0).
struct Evaluation {
  double A{}, B{}, A0{}, B0{}, A_bar{}, B_bar{};
};
Evaluation Evaluate(const model::Model& nominal, const Witness& w, double lambda_per_s);

// sup over the domain and sgn u of 1 / B0 (u_peak <= U(lambda) + alpha_M * this).
Bound MaxInverseGain(const model::Model& nominal, const Domain& domain,
                     const BoundsOptions& options);

}  // namespace pneumo::synthesize::detail
