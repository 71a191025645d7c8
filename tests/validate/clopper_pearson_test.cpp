// Clopper-Pearson bounds against tabulated values and against the binomial tail they invert.
#include "pneumo/validate/clopper_pearson.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace pneumo::validate {
namespace {

// P(X <= k) for X ~ Binomial(n, p), summed directly (an independent computation).
double BinomialCdf(std::size_t k, std::size_t n, double p) {
  double sum = 0.0;
  for (std::size_t i = 0; i <= k; ++i) {
    const double nd = static_cast<double>(n), id = static_cast<double>(i);
    const double log_term = std::lgamma(nd + 1.0) - std::lgamma(id + 1.0) - std::lgamma(nd - id + 1.0) +
                            static_cast<double>(i) * std::log(p) +
                            static_cast<double>(n - i) * std::log1p(-p);
    sum += std::exp(log_term);
  }
  return sum;
}

TEST(ClopperPearson, MatchesTabulatedOneSidedUpperBounds) {
  // Reference values: bisection on the exact binomial tail in Python (math.comb, 200 steps);
  // they agree with the published tables (0/100 -> 0.0295, 3/100 -> 0.0757, 1/10 -> 0.394).
  EXPECT_NEAR(ClopperPearsonUpper(0, 100), 0.029513049607039987, 1e-10);
  EXPECT_NEAR(ClopperPearsonUpper(0, 1000), 0.002991249545095276, 1e-11);
  EXPECT_NEAR(ClopperPearsonUpper(3, 100), 0.07571079374983009, 1e-10);
  EXPECT_NEAR(ClopperPearsonUpper(1, 10), 0.3941633024365048, 1e-10);
  EXPECT_NEAR(ClopperPearsonUpper(5, 1129), 0.009289090793186905, 1e-10);
  EXPECT_NEAR(ClopperPearsonUpper(10, 50), 0.31559606142001384, 1e-10);
}

TEST(ClopperPearson, ZeroFailuresHasTheClosedForm) {
  for (std::size_t n : {1u, 7u, 129u, 10000u})
    EXPECT_NEAR(ClopperPearsonUpper(0, n), 1.0 - std::pow(0.05, 1.0 / static_cast<double>(n)), 1e-12) << n;
  EXPECT_NEAR(ClopperPearsonUpper(0, 100, 0.99), 1.0 - std::pow(0.01, 0.01), 1e-12);
}

TEST(ClopperPearson, TheBoundLeavesFivePercentInTheBinomialTail) {
  for (auto [k, n] : {std::pair<std::size_t, std::size_t>{2, 40}, {17, 300}, {100, 1000}}) {
    const double p = ClopperPearsonUpper(k, n);
    EXPECT_NEAR(BinomialCdf(k, n, p), 0.05, 1e-9) << k << "/" << n;
  }
  EXPECT_EQ(ClopperPearsonUpper(10, 10), 1.0);
}

TEST(IncompleteBeta, KnownClosedForms) {
  for (double x : {0.0, 0.1, 0.5, 0.93, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(1.0, 1.0, x), x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(3.0, 1.0, x), x * x * x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(1.0, 4.0, x), 1.0 - std::pow(1.0 - x, 4.0), 1e-14);
  }
  EXPECT_NEAR(RegularizedIncompleteBeta(250.0, 250.0, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(InverseRegularizedIncompleteBeta(2.0, 5.0, RegularizedIncompleteBeta(2.0, 5.0, 0.3)), 0.3, 1e-13);
}

TEST(ClopperPearson, RejectsImpossibleCounts) {
  EXPECT_THROW(ClopperPearsonUpper(3, 2), std::invalid_argument);
  EXPECT_THROW(ClopperPearsonUpper(0, 0), std::invalid_argument);
  EXPECT_THROW(ClopperPearsonUpper(0, 10, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace pneumo::validate
