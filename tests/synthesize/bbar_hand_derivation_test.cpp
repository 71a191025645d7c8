// With only mass and psi uncertain, B_bar = (M0 / M) (1 + E), E in [-r_psi, r_psi] (psi > 0), so
// B_bar spans exactly [(1 - r_psi) M0 / M_max, (1 + r_psi) M0 / M_min] whatever the state.
#include <gtest/gtest.h>

#include "pneumo/model/trajectory.hpp"
#include "pneumo/synthesize/bounds.hpp"
#include "support/paper_model.hpp"

namespace pneumo::synthesize {
namespace {

model::UncertaintyBox MassAndPsiOnly(double mass_rel, double psi_rel) {
  model::UncertaintyBox box;
  box.viscous_rel = box.dry_friction_rel = box.phi_rel = 0.0;
  box.dry_friction_rate_N_per_s = 0.0;
  box.mass_rel = mass_rel;
  box.psi_rel = psi_rel;
  return box;
}

TEST(BbarBounds, MatchTheHandDerivationOnBothSides) {
  model::Model nominal = test::PaperModel();
  nominal.mechanics.dry_friction_N = 0.0;
  const Domain domain = PaperDomain(nominal, model::PaperTrajectory(0.5));
  for (const auto& [r_m, r_psi] : {std::pair{0.5, 0.05}, std::pair{0.3, 0.2}}) {
    const CertifiedBounds b =
        ComputeBounds(nominal, MassAndPsiOnly(r_m, r_psi), 1.0, domain, 15.0);
    const double M0 = nominal.mechanics.mass_kg;
    const double K_m = (1 - r_psi) * M0 / (M0 * (1 + r_m));
    const double K_M = (1 + r_psi) * M0 / (M0 * (1 - r_m));
    EXPECT_NEAR(b.K_m.lower, K_m, 1e-6 * K_m);  // certified
    EXPECT_NEAR(b.K_m.upper, K_m, 1e-6 * K_m);  // reached (independent eq. 14 at the witness)
    EXPECT_NEAR(b.K_M.upper, K_M, 1e-6 * K_M);
    EXPECT_NEAR(b.K_M.lower, K_M, 1e-6 * K_M);
    EXPECT_LE(b.K_m.lower, b.K_m.upper);
    EXPECT_GE(b.K_M.upper, b.K_M.lower);
  }
}

}  // namespace
}  // namespace pneumo::synthesize
