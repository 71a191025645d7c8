// Gains for a box fraction, and the bisection for the largest fraction that has them.
#include <cmath>
#include <sstream>

#include "bounds_detail.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/synthesize/synthesize.hpp"

namespace pneumo::synthesize {

NominalPart ComputeNominalPart(const model::Model& nominal, const Domain& domain,
                               const SynthesizeOptions& options) {
  NominalPart part;
  part.Q = detail::MaxInverseGain(nominal, domain, options.bounds).upper;
  for (double lambda : options.lambda_grid_per_s) {
    const Bound u = ComputeUPeak(nominal, domain, lambda, 0.0, options.bounds);
    part.U.push_back(u.upper);
    if (options.progress) {
      std::ostringstream line;
      line << "nominal effort at lambda " << lambda << "/s: |u| to cancel A0 in [" << u.lower
           << ", " << u.upper << "] V";
      options.progress(line.str());
    }
  }
  return part;
}

FractionCheck CheckFraction(const model::Model& nominal, const model::UncertaintyBox& box,
                            double fraction, const Domain& domain, const NominalPart& part,
                            const SynthesizeOptions& options) {
  FractionCheck check;
  GainModel& gm = check.model;
  gm.lambda_per_s = options.lambda_grid_per_s;
  gm.Q = part.Q;
  gm.U = part.U;
  for (double lambda : gm.lambda_per_s) {
    const CertifiedBounds b = ComputeBounds(nominal, box, fraction, domain, lambda, options.bounds);
    gm.C.push_back(b.C.upper);
    gm.K_m = b.K_m.lower;  // independent of lambda
    gm.K_M = b.K_M.upper;
  }
  check.feasible = gm.K_m > 0.0 && SearchGains(gm, options.search).feasible;
  if (options.progress) {
    std::ostringstream line;
    line << "box fraction " << fraction << ": K_m " << gm.K_m << ", K_M " << gm.K_M << ", C("
         << gm.lambda_per_s.front() << "/s) " << gm.C.front() << ", C(" << gm.lambda_per_s.back()
         << "/s) " << gm.C.back() << " -> " << (check.feasible ? "gains exist" : "no gains");
    options.progress(line.str());
  }
  return check;
}

double LargestFeasibleFraction(const std::function<bool(double)>& feasible, double tolerance) {
  PNEUMO_THROW_UNLESS(tolerance > 0.0, "LargestFeasibleFraction: tolerance must be > 0");
  if (feasible(1.0)) return 1.0;
  if (!feasible(0.0)) return -1.0;
  double lo = 0.0, hi = 1.0;  // feasible(lo), !feasible(hi)
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace pneumo::synthesize
