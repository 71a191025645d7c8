// The certified upper bounds are never below what dense random sampling of domain x box finds
// (1e5 seeded samples, explicit parameters, the independent eq. 14 evaluation).
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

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

// The branch and bound splits a fixed number of boxes per round and takes their results in
// order: bounds, witnesses and box counts are the same on any number of threads (two threads
// sharing one incumbent and one budget once made the last digits, and every hash, vary).
TEST(CertifiedBounds, AreTheSameOnOneTwoAndThreeThreads) {
  const model::Model m = test::PaperModel();
  model::UncertaintyBox box;
  box.mass_rel = 0.3;
  const Domain domain = PaperDomain(m, model::PaperTrajectory(m.geometry.stroke_m));
  const auto run = [&](int threads) {
    BoundsOptions o;
    o.threads = threads;
    o.max_boxes = 20'000;  // some bounds end on the budget: the count must not depend on threads
    const CertifiedBounds b = ComputeBounds(m, box, 1.0, domain, 4.0, o);
    nlohmann::json j;
    for (const Bound* x : {&b.C, &b.K_m, &b.K_M})
      j.push_back({x->upper, x->lower, x->converged, x->boxes, ToJson(x->witness, m)});
    return j.dump();
  };
  const std::string one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(3), one);
}

TEST(CertifiedBounds, NeverBelowDenseRandomSampling) {
  model::UncertaintyBox half_box;
  half_box.mass_rel = 0.3;
  half_box.phi_rel = 0.1;
  model::UncertaintyBox leaky_box;  // phi known only to about its own size: an absolute bound
  leaky_box.phi_rel = 0.05;
  leaky_box.phi_abs_kg_per_s = 2e-5;
  const std::vector<Case> cases = {{test::PaperModel(), {}, 1.0, 15.0},
                                   {test::PaperModel(), half_box, 0.5, 5.0},
                                   {BigCylinder(), {}, 1.0, 10.0},
                                   {test::PaperModel(), leaky_box, 0.8, 15.0}};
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
      w.perturbation.phi_P_offset_kg_per_s = Symmetric(&rng, r * c.box.phi_abs_kg_per_s);
      w.perturbation.phi_N_offset_kg_per_s = Symmetric(&rng, r * c.box.phi_abs_kg_per_s);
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

// An absolute leakage bound a adds g = a k r T / M (S_P / V_P + S_N / V_N) to sup |A_bar| at each
// state (quantities.hpp): so C with a lies within [C0 + min g, C0 + max g] over the domain, with
// min g at the heaviest mass and the largest volumes, max g at the lightest and the smallest.
TEST(CertifiedBounds, AnAbsoluteLeakageBoundRaisesCByWhatItAddsToTheDrift) {
  const model::Model m = test::PaperModel();
  const Domain domain = PaperDomain(m, model::PaperTrajectory(m.geometry.stroke_m));
  const DomainBox& d = domain.front();
  const double lambda = 15.0, fraction = 0.8, a = 2e-5;
  model::UncertaintyBox box;
  const CertifiedBounds without = ComputeBounds(m, box, fraction, domain, lambda);
  box.phi_abs_kg_per_s = a;
  const CertifiedBounds with = ComputeBounds(m, box, fraction, domain, lambda);
  const auto& g = m.geometry;
  const double krT = m.gas.polytropic_k * m.gas.r_J_per_kg_K * m.gas.temperature_K;
  const auto volumes = [&](double y) {
    return std::pair{g.dead_volume_P_m3 + g.area_P_m2 * (0.5 * g.stroke_m + y),
                     g.dead_volume_N_m3 + g.area_N_m2 * (0.5 * g.stroke_m - y)};
  };
  const double M_hi = m.mechanics.mass_kg * (1 + fraction * box.mass_rel);
  const double M_lo = m.mechanics.mass_kg * (1 - fraction * box.mass_rel);
  double g_min = 1e300, g_max = 0.0;
  for (double y : {d.y_m.lo, d.y_m.hi}) {  // S_P / V_P + S_N / V_N is convex in y: ends bound it
    const auto [VP, VN] = volumes(y);
    const double s = g.area_P_m2 / VP + g.area_N_m2 / VN;
    g_max = std::max(g_max, fraction * a * krT / M_lo * s);
  }
  {  // its minimum over y: at the stationary point, or an end
    double lo = 1e300;
    for (int i = 0; i <= 2000; ++i) {
      const double y = d.y_m.lo + (d.y_m.hi - d.y_m.lo) * i / 2000.0;
      const auto [VP, VN] = volumes(y);
      lo = std::min(lo, g.area_P_m2 / VP + g.area_N_m2 / VN);
    }
    g_min = fraction * a * krT / M_hi * lo;
  }
  ASSERT_GT(g_min, 0.0);
  EXPECT_GE(with.C.upper, without.C.lower + 0.999 * g_min);
  EXPECT_LE(with.C.lower, without.C.upper + 1.001 * g_max);
  // The witness of the lower side realizes the offsets at the bound, of opposite signs in P and N.
  EXPECT_DOUBLE_EQ(std::abs(with.C.witness.perturbation.phi_P_offset_kg_per_s), fraction * a);
  EXPECT_DOUBLE_EQ(with.C.witness.perturbation.phi_N_offset_kg_per_s,
                   -with.C.witness.perturbation.phi_P_offset_kg_per_s);
  EXPECT_GT(with.C.lower, without.C.lower);
}

}  // namespace
}  // namespace pneumo::synthesize
