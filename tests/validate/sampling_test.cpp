// Sample plans: the nominal and the 2^7 corners come first, random samples stay in the box,
// Latin hypercube strata are each used once, a sample depends only on (seed, index).
#include "pneumo/validate/sampling.hpp"

#include <set>

#include <gtest/gtest.h>

namespace pneumo::validate {
namespace {

TEST(SamplePlan, NominalThenEveryCornerOfTheSevenFactors) {
  const model::UncertaintyBox box;  // Table I
  const SamplePlan plan(box, {.random_runs = 5, .seed = 3});
  ASSERT_EQ(plan.size(), 1 + 128 + 5u);
  EXPECT_EQ(plan.At(0).kind, SampleKind::kNominal);
  EXPECT_EQ(ToFactors(plan.At(0).perturbation), ToFactors(model::Perturbation{}));
  const Factors r = HalfWidths(box);
  std::set<unsigned> patterns;
  for (std::size_t i = 1; i <= 128; ++i) {
    const Sample s = plan.At(i);
    EXPECT_EQ(s.kind, SampleKind::kCorner);
    EXPECT_TRUE(model::Contains(box, s.perturbation));
    const Factors f = ToFactors(s.perturbation);
    unsigned bits = 0;
    for (std::size_t d = 0; d < kFactorCount; ++d) {
      EXPECT_NEAR(std::abs(f[d] - 1.0), r[d], 1e-15);  // on a face in every factor
      bits |= (f[d] > 1.0 ? 1u : 0u) << d;
    }
    patterns.insert(bits);
  }
  EXPECT_EQ(patterns.size(), 128u);  // all 2^7 corners, none twice
  EXPECT_EQ(plan.At(129).kind, SampleKind::kRandom);
  EXPECT_THROW(plan.At(134), std::out_of_range);
}

TEST(SamplePlan, LatinHypercubeUsesEachStratumOncePerFactor) {
  const model::UncertaintyBox box;
  const std::size_t n = 50;
  const SamplePlan plan(box, {.random_runs = n, .seed = 11, .include_corners = false});
  ASSERT_EQ(plan.size(), n + 1);
  for (std::size_t d = 0; d < kFactorCount; ++d) {
    std::set<std::size_t> strata;
    for (std::size_t i = 1; i <= n; ++i) {
      const Sample s = plan.At(i);
      ASSERT_TRUE(model::Contains(box, s.perturbation));
      const double unit = 0.5 * (ToUnit(box, s.perturbation)[d] + 1.0);
      strata.insert(static_cast<std::size_t>(unit * static_cast<double>(n)));
    }
    EXPECT_EQ(strata.size(), n) << FactorNames()[d];
  }
}

TEST(SamplePlan, ASampleDependsOnlyOnSeedAndIndex) {
  const model::UncertaintyBox box;
  const SamplePlan a(box, {.random_runs = 20, .seed = 5, .method = SamplingMethod::kUniform});
  const SamplePlan b(box, {.random_runs = 400, .seed = 5, .method = SamplingMethod::kUniform});
  const SamplePlan c(box, {.random_runs = 20, .seed = 6, .method = SamplingMethod::kUniform});
  for (std::size_t i : {0u, 7u, 140u, 148u}) {
    EXPECT_EQ(ToFactors(a.At(i).perturbation), ToFactors(b.At(i).perturbation)) << i;
    EXPECT_EQ(a.At(i).sensor_seed, b.At(i).sensor_seed) << i;
    EXPECT_NE(a.At(i).sensor_seed, c.At(i).sensor_seed) << i;
  }
  EXPECT_NE(ToFactors(a.At(140).perturbation), ToFactors(c.At(140).perturbation));
}

// formats.md's phi_abs_kg_per_s rides on the phi coordinates: a corner's leakage offsets are
// +-a with the phi factors' signs, every sample stays inside the box, and a = 0 plans as before.
TEST(SamplePlan, TheAbsoluteLeakageBoundShiftsPhiWithItsFactorAndOnlyWhenNonZero) {
  model::UncertaintyBox box;
  const SamplePlan plain(box, {.random_runs = 50, .seed = 5});
  box.phi_abs_kg_per_s = 3e-5;
  const SamplePlan leaky(box, {.random_runs = 50, .seed = 5});
  ASSERT_EQ(plain.size(), leaky.size());
  for (std::size_t i = 0; i < leaky.size(); ++i) {
    const Sample a = plain.At(i), b = leaky.At(i);
    EXPECT_EQ(a.perturbation.phi_P_offset_kg_per_s, 0.0);
    EXPECT_EQ(ToFactors(a.perturbation), ToFactors(b.perturbation)) << i;
    EXPECT_EQ(a.sensor_seed, b.sensor_seed);
    EXPECT_TRUE(model::Contains(box, b.perturbation)) << i;
    // offset / a = (factor - 1) / r: one unit coordinate drives both
    EXPECT_NEAR(b.perturbation.phi_P_offset_kg_per_s / 3e-5, (b.perturbation.phi_P - 1.0) / box.phi_rel, 1e-12);
    EXPECT_NEAR(b.perturbation.phi_N_offset_kg_per_s / 3e-5, (b.perturbation.phi_N - 1.0) / box.phi_rel, 1e-12);
  }
  const Sample corner = leaky.At(1 + (1u << kPhiP));  // phi_P high, every other factor low
  EXPECT_DOUBLE_EQ(corner.perturbation.phi_P_offset_kg_per_s, 3e-5);
  EXPECT_DOUBLE_EQ(corner.perturbation.phi_N_offset_kg_per_s, -3e-5);
  // A box of the absolute bound alone: the offsets carry the coordinates, and back.
  box.phi_rel = 0.0;
  const Factors z = {0.1, -0.2, 0.3, 0.5, -0.75, 0.0, 1.0};
  const model::Perturbation p = FromUnit(box, z);
  EXPECT_EQ(p.phi_P, 1.0);
  EXPECT_DOUBLE_EQ(p.phi_N_offset_kg_per_s, -0.75 * 3e-5);
  EXPECT_NEAR(ToUnit(box, p)[kPhiP], 0.5, 1e-12);
  EXPECT_NEAR(ToUnit(box, p)[kPhiN], -0.75, 1e-12);
}

TEST(SamplePlan, ParsesMethodNames) {
  EXPECT_EQ(ParseSamplingMethod("lhs"), SamplingMethod::kLatinHypercube);
  EXPECT_EQ(ParseSamplingMethod("uniform"), SamplingMethod::kUniform);
  EXPECT_THROW(ParseSamplingMethod("sobol"), std::invalid_argument);
}

}  // namespace
}  // namespace pneumo::validate
