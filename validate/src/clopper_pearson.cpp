#include "pneumo/validate/clopper_pearson.hpp"

#include <cmath>
#include <limits>

#include "pneumo/model/errors.hpp"

namespace pneumo::validate {
namespace {

// The continued fraction of I_x(a, b) (Numerical Recipes' betacf, modified Lentz).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return h;
}

// std::lgamma writes the global signgam, a data race when threads judge at once; lgamma_r does not.
double LogGamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  PNEUMO_THROW_UNLESS(a > 0.0 && b > 0.0 && x >= 0.0 && x <= 1.0,
                      "RegularizedIncompleteBeta: needs a, b > 0 and x in [0, 1]");
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  // x^a (1 - x)^b / B(a, b), in logarithms to stay finite for large a, b.
  const double log_front = LogGamma(a + b) - LogGamma(a) - LogGamma(b) + a * std::log(x) +
                           b * std::log1p(-x);
  const double front = std::exp(log_front);
  // The fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry otherwise.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double InverseRegularizedIncompleteBeta(double a, double b, double p) {
  PNEUMO_THROW_UNLESS(p >= 0.0 && p <= 1.0, "InverseRegularizedIncompleteBeta: p in [0, 1]");
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RegularizedIncompleteBeta(a, b, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double ClopperPearsonUpper(std::size_t failures, std::size_t runs, double confidence) {
  PNEUMO_THROW_UNLESS(runs > 0 && failures <= runs, "ClopperPearsonUpper: needs 0 <= k <= n, n > 0");
  PNEUMO_THROW_UNLESS(confidence > 0.0 && confidence < 1.0,
                      "ClopperPearsonUpper: confidence must lie in (0, 1)");
  if (failures == runs) return 1.0;
  return InverseRegularizedIncompleteBeta(static_cast<double>(failures) + 1.0,
                                          static_cast<double>(runs - failures), confidence);
}

}  // namespace pneumo::validate
