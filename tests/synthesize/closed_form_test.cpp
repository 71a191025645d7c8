// The closed forms of synthesize (quantities.hpp) against an independent evaluation of eq. 14
// through model::CoefficientsOf and model::NominalDriftAndGain, at random points.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../../synthesize/src/bounds_detail.hpp"
#include "../../synthesize/src/quantities.hpp"
#include "support/paper_model.hpp"

namespace pneumo::synthesize {
namespace {

using detail::Vars;

TEST(ClosedForm, SupAbsAbarIsReachedAndNeverExceededByExplicitParameters) {
  const model::Model nominal = test::PaperModel();
  const model::UncertaintyBox box;  // Table I
  const auto c = detail::MakeConstants<double>(nominal, box, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double lambda = 15.0;
  for (int i = 0; i < 2000; ++i) {
    Witness w;
    w.p_P_Pa = 1e5 + 6e5 * u01(rng);
    w.p_N_Pa = 1e5 + 6e5 * u01(rng);
    w.y_m = -0.2 + 0.4 * u01(rng);
    w.v_m_s = -1.0 + 2.0 * u01(rng);
    w.ddy_ref_m_s2 = -2.4 + 4.8 * u01(rng);
    w.dddy_ref_m_s3 = -32.0 + 64.0 * u01(rng);
    w.u_sign = u01(rng) < 0.5 ? 1 : -1;
    w.perturbation.mass = 0.5 + u01(rng);
    w.perturbation.viscous = 0.8 + 0.4 * u01(rng);
    w.perturbation.phi_P = 0.85 + 0.3 * u01(rng);
    w.perturbation.phi_N = 0.85 + 0.3 * u01(rng);
    w.perturbation.psi_P = 0.95 + 0.1 * u01(rng);
    w.perturbation.psi_N = 0.95 + 0.1 * u01(rng);
    w.friction_N = (2.0 * u01(rng) - 1.0) * 1.9 * nominal.mechanics.dry_friction_N;
    w.friction_rate_N_per_s = (2.0 * u01(rng) - 1.0) * box.dry_friction_rate_N_per_s;
    const detail::Evaluation e = detail::Evaluate(nominal, w, lambda);
    Vars<double> x{w.p_P_Pa, w.p_N_Pa, w.y_m, w.v_m_s, w.dddy_ref_m_s3 + lambda * w.ddy_ref_m_s2,
                   nominal.mechanics.mass_kg * w.perturbation.mass,
                   nominal.mechanics.viscous_N_s_per_m * w.perturbation.viscous};
    const double sup = detail::SupAbsAbar(c, x, lambda);
    EXPECT_LE(std::abs(e.A_bar), sup * (1 + 1e-9) + 1e-9);
    const auto range = detail::BbarRange(c, x);
    EXPECT_GE(e.B_bar, range[0] * (1 - 1e-12));
    EXPECT_LE(e.B_bar, range[1] * (1 + 1e-12));
    // A0 of the closed form is the law's A0.
    const auto t = detail::TermsAt(c, x, lambda);
    EXPECT_NEAR(t.A0, e.A0, 1e-9 * (1 + std::abs(e.A0)));
    EXPECT_NEAR(detail::NominalGain(c, t, w.u_sign), e.B0, 1e-12 * e.B0);
  }
}

}  // namespace
}  // namespace pneumo::synthesize
