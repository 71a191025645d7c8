#include "pneumo/tune/proof.hpp"

namespace pneumo::tune {

synthesize::Domain ProofDomain(synthesize::DomainKind kind, const model::Model& nominal,
                               const model::UncertaintyBox& box,
                               const model::Trajectory& trajectory,
                               const model::ControllerSettings& g) {
  if (kind == synthesize::DomainKind::kPaper) return synthesize::PaperDomain(nominal, trajectory);
  synthesize::TubeOptions t;
  t.sim_mass_factors = {1.0 - box.mass_rel, 1.0, 1.0 + box.mass_rel};
  t.sim_alpha_m = g.alpha_m;
  t.sim_alpha_M = g.alpha_M;
  t.sim_lambda_per_s = g.lambda_per_s;
  t.sample_time_s = g.sample_time_s;
  t.u_max_V = g.u_max_V;
  return synthesize::TubeDomain(nominal, box, trajectory, t);
}

Proof LargestProvenFraction(const model::Model& nominal, const model::UncertaintyBox& box,
                            const synthesize::Domain& domain,
                            const model::ControllerSettings& gains,
                            const synthesize::BoundsOptions& options, double tolerance) {
  Proof proof;
  // The bisection's predicate keeps the certificate of the largest fraction that held.
  const auto holds = [&](double fraction) {
    ++proof.certifications;
    synthesize::Certificate c = synthesize::Certify(nominal, box, fraction, domain, gains, options);
    const bool ok = c.holds;
    if (ok && (!proof.holds || fraction > proof.box_fraction)) {
      proof.holds = true;
      proof.box_fraction = fraction;
      proof.certificate = std::move(c);
    } else if (!proof.holds && fraction == 0.0) {
      proof.certificate = std::move(c);  // what fails on the nominal model itself
    }
    return ok;
  };
  const double rho = synthesize::LargestFeasibleFraction(holds, tolerance);
  if (rho < 0.0) {
    proof.box_fraction = 0.0;
    proof.holds = false;
  }
  return proof;
}

}  // namespace pneumo::tune
