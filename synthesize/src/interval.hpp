// The interval type of the certified side: Boost.Interval with outward rounding done without
// touching the FPU rounding mode. Each endpoint is computed in round-to-nearest (error <= 1/2 ulp)
// and then moved one ulp outwards, so the enclosure is rigorous without -frounding-math and
// whatever the compiler does to the rounding mode (no safety factor needed).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <boost/numeric/interval.hpp>

namespace pneumo::synthesize::detail {

// The next double towards +inf / -inf (finite inputs; inf and NaN pass through).
inline double NextUp(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;  // +inf, NaN
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  auto bits = std::bit_cast<std::uint64_t>(x);
  bits = x > 0.0 ? bits + 1 : bits - 1;
  return std::bit_cast<double>(bits);
}
inline double NextDown(double x) { return -NextUp(-x); }

struct OutwardRounding {
  void init() {}
  template <class U>
  double conv_down(const U& v) { return NextDown(static_cast<double>(v)); }
  template <class U>
  double conv_up(const U& v) { return NextUp(static_cast<double>(v)); }
  double add_down(double x, double y) { return NextDown(x + y); }
  double add_up(double x, double y) { return NextUp(x + y); }
  double sub_down(double x, double y) { return NextDown(x - y); }
  double sub_up(double x, double y) { return NextUp(x - y); }
  double mul_down(double x, double y) { return NextDown(x * y); }
  double mul_up(double x, double y) { return NextUp(x * y); }
  double div_down(double x, double y) { return NextDown(x / y); }
  double div_up(double x, double y) { return NextUp(x / y); }
  double median(double x, double y) { return 0.5 * (x + y); }
  double sqrt_down(double x) { return NextDown(std::sqrt(x)); }
  double sqrt_up(double x) { return NextUp(std::sqrt(x)); }
  double int_down(double x) { return std::floor(x); }
  double int_up(double x) { return std::ceil(x); }
  double force_rounding(double x) { return x; }
  double to_int(double x) { return std::nearbyint(x); }
  void downward() {}
  void upward() {}
  void to_nearest() {}
  using unprotected_rounding = OutwardRounding;
};

using Interval = boost::numeric::interval<
    double, boost::numeric::interval_lib::policies<
                OutwardRounding, boost::numeric::interval_lib::checking_base<double>>>;

// An exact (degenerate) interval from a double that is exactly the intended value.
inline Interval Exact(double x) { return Interval(x, x); }

}  // namespace pneumo::synthesize::detail
