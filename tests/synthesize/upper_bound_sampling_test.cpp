// The certified upper bounds are never below what dense random sampling of domain x box finds
// (1e5 seeded samples, explicit parameters, the independent eq. 14 evaluation).
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../../synthesize/src/bounds_detail.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/synthesize/bounds.hpp"
#include "support/paper_model.hpp"

namespace pneumo::synthesize {
namespace {

struct Case {
  model::Model nominal;
  model::UncertaintyBox box;
  double fraction;
  double lambda;
};

model::Model BigCylinder() {  // 50/20 mm bore and rod, 1 m stroke, 60 kg
  model::Model m = test::PaperModel();
  const double pi = 3.14159265358979;
  m.geometry.area_P_m2 = pi * 0.025 * 0.025;
  m.geometry.area_N_m2 = m.geometry.area_P_m2 - pi * 0.01 * 0.01;
  m.geometry.stroke_m = 1.0;
  m.geometry.dead_volume_P_m3 = m.geometry.dead_volume_N_m3 = 3e-5;
  m.mechanics.mass_kg = 60.0;
  m.mechanics.external_force_N = 1e5 * (m.geometry.area_P_m2 - m.geometry.area_N_m2);
  return m;
}

double Uniform(std::mt19937_64* rng, const Range& r) {
  return std::uniform_real_distribution<double>(r.lo, r.hi)(*rng);
}
double Symmetric(std::mt19937_64* rng, double half) {
  return std::uniform_real_distribution<double>(-half, half)(*rng);
}

TEST(CertifiedBounds, NeverBelowDenseRandomSampling) {
  model::UncertaintyBox half_box;
  half_box.mass_rel = 0.3;
  half_box.phi_rel = 0.1;
  const std::vector<Case> cases = {{test::PaperModel(), {}, 1.0, 15.0},
                                   {test::PaperModel(), half_box, 0.5, 5.0},
                                   {BigCylinder(), {}, 1.0, 10.0}};
  std::mt19937_64 rng(20240611);
  for (const Case& c : cases) {
    const Domain domain = PaperDomain(c.nominal, model::PaperTrajectory(c.nominal.geometry.stroke_m));
    const CertifiedBounds b = ComputeBounds(c.nominal, c.box, c.fraction, domain, c.lambda);
    const double alpha_M = 500.0;
    const Bound u = ComputeUPeak(c.nominal, domain, c.lambda, alpha_M);
    ASSERT_TRUE(std::isfinite(b.C.upper) && std::isfinite(u.upper));
    EXPECT_LE(b.C.lower, b.C.upper);
    EXPECT_LT(b.C.relative_gap(), 0.05);
    const DomainBox& d = domain.front();
    const double r = c.fraction;
    double max_abar = 0.0, min_bbar = 1e300, max_bbar = 0.0, max_u = 0.0;
    for (int i = 0; i < 100000; ++i) {
      Witness w;
      w.p_P_Pa = Uniform(&rng, d.p_P_Pa);
      w.p_N_Pa = Uniform(&rng, d.p_N_Pa);
      w.y_m = Uniform(&rng, d.y_m);
      w.v_m_s = Uniform(&rng, d.v_m_s);
      w.ddy_ref_m_s2 = Uniform(&rng, d.ddy_ref_m_s2);
      w.dddy_ref_m_s3 = Uniform(&rng, d.dddy_ref_m_s3);
      w.u_sign = (i % 2) ? 1 : -1;
      w.perturbation.mass = 1 + Symmetric(&rng, r * c.box.mass_rel);
      w.perturbation.viscous = 1 + Symmetric(&rng, r * c.box.viscous_rel);
      w.perturbation.phi_P = 1 + Symmetric(&rng, r * c.box.phi_rel);
      w.perturbation.phi_N = 1 + Symmetric(&rng, r * c.box.phi_rel);
      w.perturbation.psi_P = 1 + Symmetric(&rng, r * c.box.psi_rel);
      w.perturbation.psi_N = 1 + Symmetric(&rng, r * c.box.psi_rel);
      w.friction_N = Symmetric(&rng, (1 + r * c.box.dry_friction_rel) * c.nominal.mechanics.dry_friction_N);
      w.friction_rate_N_per_s = Symmetric(&rng, r * c.box.dry_friction_rate_N_per_s);
      const detail::Evaluation e = detail::Evaluate(c.nominal, w, c.lambda);
      max_abar = std::max(max_abar, std::abs(e.A_bar));
      min_bbar = std::min(min_bbar, e.B_bar);
      max_bbar = std::max(max_bbar, e.B_bar);
      max_u = std::max(max_u, std::max(0.0, alpha_M - w.u_sign * e.A0) / e.B0);
    }
    EXPECT_LE(max_abar, b.C.upper);
    EXPECT_GE(min_bbar, b.K_m.lower);
    EXPECT_LE(max_bbar, b.K_M.upper);
    EXPECT_LE(max_u, u.upper);
    // The global search reaches at least what random sampling does (its witness is real).
    EXPECT_GE(b.C.lower, 0.99 * max_abar);
  }
}

}  // namespace
}  // namespace pneumo::synthesize
