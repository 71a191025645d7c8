// Smoothing, derivatives and robust statistics of sampled signals (private).
#pragma once

#include <span>
#include <vector>

namespace pneumo::identify::detail {

// Savitzky-Golay on the actual sample times: at every sample, the least-squares polynomial of
// `order` over the 2 half_width + 1 nearest samples (shifted inward at the ends); its value and
// first and second time derivatives there.
struct Smoothed {
  std::vector<double> value, d1, d2;
};
Smoothed LocalPolynomial(std::span<const double> t_s, std::span<const double> x, int half_width,
                         int order);

// Standard deviation of white noise on a smooth signal, from the median absolute third
// difference (var(x[i+3] - 3x[i+2] + 3x[i+1] - x[i]) = 20 sigma^2 for white noise).
double NoiseSigma(std::span<const double> x);

// q-quantile (0..1) by nth_element on a copy; 0 for an empty input.
double Quantile(std::vector<double> values, double q);

// 1.4826 median |x| (a robust standard deviation of zero-mean residuals).
double RobustScale(std::vector<double> residuals);

// 100 (1 - |model - measured| / |measured - mean(measured)|); -inf..100.
double FitPercent(std::span<const double> measured, std::span<const double> model);

}  // namespace pneumo::identify::detail
