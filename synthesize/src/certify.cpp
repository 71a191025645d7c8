// Certification of given gains: the bounds at their lambda, u_peak at their alpha_M, eq. 18.
#include "bounds_detail.hpp"
#include "pneumo/synthesize/synthesize.hpp"

namespace pneumo::synthesize {

Certificate Certify(const model::Model& nominal, const model::UncertaintyBox& box,
                    double fraction, const Domain& domain, const model::ControllerSettings& gains,
                    const BoundsOptions& options) {
  Certificate c;
  c.box = box;
  c.box_fraction = fraction;
  c.domain = domain;
  c.bounds = ComputeBounds(nominal, box, fraction, domain, gains.lambda_per_s, options);
  c.u_peak = ComputeUPeak(nominal, domain, gains.lambda_per_s, gains.alpha_M, options);
  const double C = c.bounds.C.upper, K_m = c.bounds.K_m.lower, K_M = c.bounds.K_M.upper;
  c.alpha_m_Km_minus_C = K_m * gains.alpha_m - C;
  c.twisting_margin = (K_m * gains.alpha_M - C) - (K_M * gains.alpha_m + C);
  c.u_peak_V = c.u_peak.upper;
  c.u_max_V = gains.u_max_V;
  c.min_B0 = 1.0 / detail::MaxInverseGain(nominal, domain, options).upper;
  c.holds = c.alpha_m_Km_minus_C > 0.0 && c.twisting_margin > 0.0 && c.u_peak_V <= c.u_max_V &&
            gains.alpha_m > 0.0 && gains.alpha_M > gains.alpha_m;
  return c;
}

}  // namespace pneumo::synthesize
