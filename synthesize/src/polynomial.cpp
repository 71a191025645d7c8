#include "polynomial.hpp"

#include <algorithm>
#include <limits>

#include "pneumo/model/params.hpp"

namespace pneumo::synthesize::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Interval Intersect(const Interval& a, const Interval& b) {
  return Interval(std::max(a.lower(), b.lower()), std::min(a.upper(), b.upper()));
}

}  // namespace

double Polynomial<double>::operator()(double p_Pa) const {
  const double x = p_Pa / model::kPascalPerBar;
  double r = 0.0;
  for (auto it = c_.rbegin(); it != c_.rend(); ++it) r = r * x + *it;
  return r;
}

Polynomial<Interval>::Polynomial(const std::vector<double>& coefficients, double p_lo_Pa,
                                 double p_hi_Pa, int cells) {
  for (double c : coefficients) c_.push_back(Interval(c));
  for (std::size_t i = 1; i < coefficients.size(); ++i)
    dc_.push_back(Interval(coefficients[i]) * double(i));  // exact for small i (rounded outward)
  // Padded so that a query [p_lo, p_hi] / 1e5, rounded outwards, still falls inside the table.
  const double x0 = (p_lo_Pa / model::kPascalPerBar) * (1.0 - 1e-9);
  const double x1 = (p_hi_Pa / model::kPascalPerBar) * (1.0 + 1e-9);
  leaves_ = 1;
  while (leaves_ < static_cast<std::size_t>(cells)) leaves_ *= 2;
  edges_.resize(leaves_ + 1);
  for (std::size_t i = 0; i <= leaves_; ++i)
    edges_[i] = x0 + (x1 - x0) * (static_cast<double>(i) / static_cast<double>(leaves_));
  edges_[leaves_] = x1;
  lo_.assign(2 * leaves_, kInf);
  hi_.assign(2 * leaves_, -kInf);
  for (std::size_t i = 0; i < leaves_; ++i) {
    const Interval cell(edges_[i], edges_[i + 1]);
    const Interval e = Intersect(Horner(c_, cell), MeanValue(cell));
    lo_[leaves_ + i] = e.lower();
    hi_[leaves_ + i] = e.upper();
  }
  for (std::size_t i = leaves_ - 1; i >= 1; --i) {
    lo_[i] = std::min(lo_[2 * i], lo_[2 * i + 1]);
    hi_[i] = std::max(hi_[2 * i], hi_[2 * i + 1]);
  }
}

Interval Polynomial<Interval>::Horner(const std::vector<Interval>& c, const Interval& x) const {
  Interval r(0.0);
  for (auto it = c.rbegin(); it != c.rend(); ++it) r = r * x + *it;
  return r;
}

Interval Polynomial<Interval>::MeanValue(const Interval& x) const {
  const Interval m(boost::numeric::median(x));
  return Horner(c_, m) + Horner(dc_, x) * (x - m);
}

Interval Polynomial<Interval>::TableHull(const Interval& x) const {
  if (leaves_ == 0 || x.lower() < edges_.front() || x.upper() > edges_.back())
    return Interval(-kInf, kInf);
  // First cell whose upper edge reaches x.lower, last cell whose lower edge is below x.upper.
  std::size_t i0 = static_cast<std::size_t>(
      std::upper_bound(edges_.begin() + 1, edges_.end(), x.lower()) - edges_.begin() - 1);
  std::size_t i1 = static_cast<std::size_t>(
      std::lower_bound(edges_.begin(), edges_.end() - 1, x.upper()) - edges_.begin());
  i1 = std::min(leaves_ - 1, i1 > 0 ? i1 - 1 : 0);
  if (edges_[i1 + 1] < x.upper()) i1 = std::min(leaves_ - 1, i1 + 1);
  i0 = std::min(i0, i1);
  double lo = kInf, hi = -kInf;
  for (std::size_t l = i0 + leaves_, r = i1 + leaves_ + 1; l < r; l /= 2, r /= 2) {
    if (l & 1) lo = std::min(lo, lo_[l]), hi = std::max(hi, hi_[l]), ++l;
    if (r & 1) --r, lo = std::min(lo, lo_[r]), hi = std::max(hi, hi_[r]);
  }
  return Interval(lo, hi);
}

Interval Polynomial<Interval>::operator()(const Interval& p_Pa) const {
  const Interval x = p_Pa / model::kPascalPerBar;
  Interval e = Intersect(Horner(c_, x), MeanValue(x));
  return Intersect(e, TableHull(x));
}

}  // namespace pneumo::synthesize::detail
