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

TEST(SamplePlan, ParsesMethodNames) {
  EXPECT_EQ(ParseSamplingMethod("lhs"), SamplingMethod::kLatinHypercube);
  EXPECT_EQ(ParseSamplingMethod("uniform"), SamplingMethod::kUniform);
  EXPECT_THROW(ParseSamplingMethod("sobol"), std::invalid_argument);
}

}  // namespace
}  // namespace pneumo::validate
