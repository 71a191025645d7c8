// Private: the flow polynomials (ascending powers of p / 1e5 Pa) for the two sides.
//  - double: Horner.
//  - Interval: the intersection of three rigorous enclosures: Horner in intervals; the mean-value
//    form p(m) + p'(X) (X - m); and the hull of a precomputed table of cell enclosures (cells of
//    the pressure range, each enclosed by its mean-value form, queried with a segment tree).
//    Horner alone overestimates badly where a polynomial is a small difference of large terms
//    (psi near the supply or exhaust pressure), which is exactly where B0 is smallest.
#pragma once

#include <vector>

#include "interval.hpp"

namespace pneumo::synthesize::detail {

template <typename T>
class Polynomial;

template <>
class Polynomial<double> {
 public:
  Polynomial() = default;
  Polynomial(const std::vector<double>& coefficients, double /*p_lo_Pa*/, double /*p_hi_Pa*/)
      : c_(coefficients) {}
  double operator()(double p_Pa) const;

 private:
  std::vector<double> c_;
};

template <>
class Polynomial<Interval> {
 public:
  Polynomial() = default;
  // The table covers [p_lo_Pa, p_hi_Pa]; queries outside it use the first two enclosures only.
  Polynomial(const std::vector<double>& coefficients, double p_lo_Pa, double p_hi_Pa,
             int cells = 4096);
  Interval operator()(const Interval& p_Pa) const;

 private:
  Interval Horner(const std::vector<Interval>& c, const Interval& x) const;
  Interval MeanValue(const Interval& x) const;  // x in bar
  Interval TableHull(const Interval& x) const;  // x in bar; whole real line when outside

  std::vector<Interval> c_, dc_;  // coefficients and those of the derivative (exact)
  std::vector<double> edges_;     // cell i is [edges_[i], edges_[i + 1]] (bar)
  std::vector<double> lo_, hi_;   // segment tree over cells: min of lower, max of upper ends
  std::size_t leaves_{};
};

}  // namespace pneumo::synthesize::detail
