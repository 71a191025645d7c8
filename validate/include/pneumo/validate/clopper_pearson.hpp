// Exact (Clopper-Pearson) binomial bounds on a failure probability, with the regularized
// incomplete beta function and its inverse written out here (no statistics library).
//
// With k failures in n independent runs, the one-sided upper bound at confidence c is the p at
// which seeing k or fewer failures has probability 1 - c:
//   sum_{i<=k} C(n, i) p^i (1 - p)^(n - i) = 1 - c   <=>   p = I^{-1}_c(k + 1, n - k),
// and 1 when k = n. For k = 0 it is 1 - (1 - c)^(1/n): 0 in 100 -> 0.0295 at 95 %.
#pragma once

#include <cstddef>

namespace pneumo::validate {

// I_x(a, b) for a, b > 0 and x in [0, 1] (continued fraction, modified Lentz; ~1e-14 relative).
double RegularizedIncompleteBeta(double a, double b, double x);

// The x in [0, 1] with I_x(a, b) = p, by bisection (I is increasing in x) to 1e-15.
double InverseRegularizedIncompleteBeta(double a, double b, double p);

// The one-sided upper bound on the failure probability. Throws std::invalid_argument when
// failures > runs, runs = 0 or confidence is not in (0, 1).
double ClopperPearsonUpper(std::size_t failures, std::size_t runs, double confidence = 0.95);

}  // namespace pneumo::validate
