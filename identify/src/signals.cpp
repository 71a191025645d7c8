#include "signals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "pneumo/model/errors.hpp"

namespace pneumo::identify::detail {

Smoothed LocalPolynomial(std::span<const double> t_s, std::span<const double> x, int half_width,
                         int order) {
  PNEUMO_CHECK(t_s.size() == x.size());
  const int n = static_cast<int>(x.size());
  Smoothed out;
  out.value.assign(x.begin(), x.end());
  out.d1.assign(x.size(), 0.0);
  out.d2.assign(x.size(), 0.0);
  const int width = 2 * half_width + 1;
  if (n < width || n < order + 1) return out;
  // Rows of the pseudo-inverse for value, d1, d2 at window offset `at` (sample i = first + at),
  // on times scaled by the window span.
  auto filters = [&](int first, int at, Eigen::MatrixXd* rows, double* scale) {
    Eigen::MatrixXd A(width, order + 1);
    *scale = std::max(t_s[first + width - 1] - t_s[first], 1e-12);
    for (int r = 0; r < width; ++r) {
      const double tau = (t_s[first + r] - t_s[first + at]) / *scale;
      double power = 1.0;
      for (int c = 0; c <= order; ++c, power *= tau) A(r, c) = power;
    }
    *rows = A.completeOrthogonalDecomposition().pseudoInverse();
  };
  // Evenly sampled logs (the usual case) share one filter per window offset.
  bool uniform = true;
  const double h = (t_s[n - 1] - t_s[0]) / (n - 1);
  for (int i = 1; i < n && uniform; ++i)
    uniform = std::abs(t_s[i] - t_s[i - 1] - h) <= 1e-6 * h;
  std::vector<Eigen::MatrixXd> cache(uniform ? width : 0);
  std::vector<double> cache_scale(cache.size());
  for (int i = 0; i < n; ++i) {
    const int first = std::clamp(i - half_width, 0, n - width);
    const int at = i - first;
    Eigen::MatrixXd local;
    double scale = 0.0;
    const Eigen::MatrixXd* rows = &local;
    if (uniform) {
      if (cache[at].size() == 0) filters(first, at, &cache[at], &cache_scale[at]);
      rows = &cache[at];
      scale = cache_scale[at];
    } else {
      filters(first, at, &local, &scale);
    }
    double c0 = 0.0, c1 = 0.0, c2 = 0.0;
    for (int r = 0; r < width; ++r) {
      const double xr = x[first + r];
      c0 += (*rows)(0, r) * xr;
      if (order >= 1) c1 += (*rows)(1, r) * xr;
      if (order >= 2) c2 += (*rows)(2, r) * xr;
    }
    out.value[i] = c0;
    out.d1[i] = c1 / scale;
    out.d2[i] = 2.0 * c2 / (scale * scale);
  }
  return out;
}

double NoiseSigma(std::span<const double> x) {
  if (x.size() < 8) return 0.0;
  std::vector<double> d;
  d.reserve(x.size());
  for (std::size_t i = 0; i + 3 < x.size(); ++i)
    d.push_back(std::abs(x[i + 3] - 3.0 * x[i + 2] + 3.0 * x[i + 1] - x[i]));
  return 1.4826 * Quantile(std::move(d), 0.5) / std::sqrt(20.0);
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

double RobustScale(std::vector<double> residuals) {
  for (double& r : residuals) r = std::abs(r);
  return 1.4826 * Quantile(std::move(residuals), 0.5);
}

double FitPercent(std::span<const double> measured, std::span<const double> model) {
  PNEUMO_CHECK(measured.size() == model.size());
  if (measured.empty()) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (double m : measured) mean += m;
  mean /= double(measured.size());
  double err = 0.0, var = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    err += (model[i] - measured[i]) * (model[i] - measured[i]);
    var += (measured[i] - mean) * (measured[i] - mean);
  }
  if (var <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * (1.0 - std::sqrt(err / var));
}

}  // namespace pneumo::identify::detail
