#include "friction_rate.hpp"

#include <algorithm>
#include <cmath>

#include "signals.hpp"

namespace pneumo::identify::detail {
namespace {

constexpr int kBins = 24;               // geometric speed bins over the sliding speeds
constexpr std::size_t kMinPerBin = 20;  // a bin's mean is used only with this many samples

struct Bin {
  double speed_sum{}, force_sum{}, force_sq{};
  std::size_t n{};
};

// Weighted least squares of F = c + d e(v) for fixed v_s: closed form in (c, d).
struct LineFit {
  double c{}, d{}, sse{}, d_se{};
};
LineFit FitFor(const std::vector<Bin>& bins, double vs) {
  double W = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (const Bin& b : bins) {
    const double w = static_cast<double>(b.n), v = b.speed_sum / w, x = std::exp(-(v / vs) * (v / vs));
    const double y = b.force_sum / w;
    W += w, Sx += w * x, Sy += w * y, Sxx += w * x * x, Sxy += w * x * y;
  }
  LineFit f;
  const double det = W * Sxx - Sx * Sx;
  if (det <= 1e-12 * W * W) {  // e(v) nearly constant over the data: no slope can be told
    f.c = Sy / W;
    f.d = 0.0;
  } else {
    f.d = std::max(0.0, (W * Sxy - Sx * Sy) / det);  // friction does not rise towards rest
    f.c = (Sy - f.d * Sx) / W;
  }
  double within = 0.0;  // the samples' scatter around their bin means
  std::size_t n = 0;
  for (const Bin& b : bins) {
    const double w = static_cast<double>(b.n), v = b.speed_sum / w;
    const double r = b.force_sum / w - f.c - f.d * std::exp(-(v / vs) * (v / vs));
    f.sse += w * r * r;
    within += b.force_sq - b.force_sum * b.force_sum / w;
    n += b.n;
  }
  // The slope's standard error from the residual variance per sample (scatter + misfit).
  const double sigma2 = (within + f.sse) / std::max<double>(1.0, static_cast<double>(n) - 2.0);
  f.d_se = det > 1e-12 * W * W ? std::sqrt(sigma2 * W / det) : 0.0;
  return f;
}

}  // namespace

FrictionRate DeriveFrictionRate(const model::Model& m, const std::vector<PreparedLog>& logs,
                                const std::vector<double>& masses_kg, double breakaway_N) {
  const auto& g = m.geometry;
  const double b = m.mechanics.viscous_N_s_per_m;
  struct Point { double speed, force, accel; };
  std::vector<Point> points;
  for (std::size_t l = 0; l < logs.size() && l < masses_kg.size(); ++l) {
    const PreparedLog& log = logs[l];
    for (std::size_t i = 0; i + 1 < log.n; ++i) {
      if (log.mode[i] == IntervalMode::kSlow) continue;
      const double dir = log.mode[i] == IntervalMode::kForward ? 1.0 : -1.0;
      if (log.v[i] * dir <= 0.0) continue;
      const double drive = g.area_P_m2 * log.p_P[i] - g.area_N_m2 * log.p_N[i] -
                           m.mechanics.external_force_N - b * log.v[i] - masses_kg[l] * log.a[i];
      points.push_back({std::abs(log.v[i]), dir * drive, std::abs(log.a[i])});
    }
  }
  FrictionRate out;
  if (points.size() < kMinPerBin * 3) return out;
  double v_lo = points[0].speed, v_hi = v_lo;
  for (const Point& p : points) v_lo = std::min(v_lo, p.speed), v_hi = std::max(v_hi, p.speed);
  if (!(v_hi > v_lo)) return out;
  std::vector<Bin> all(kBins);
  const double span = std::log(v_hi / v_lo);
  for (const Point& p : points) {
    const int k = std::min(kBins - 1, static_cast<int>(kBins * std::log(p.speed / v_lo) / span));
    Bin& bin = all[static_cast<std::size_t>(k)];
    bin.speed_sum += p.speed, bin.force_sum += p.force, bin.force_sq += p.force * p.force, ++bin.n;
  }
  std::vector<Bin> bins;
  for (const Bin& bin : all)
    if (bin.n >= kMinPerBin) bins.push_back(bin);
  if (bins.size() < 3) return out;
  // v_s on a grid from the slowest speed seen (a drop below it is invisible, and outside the
  // sliding the certificate covers) to the fastest.
  const double v_min = bins.front().speed_sum / static_cast<double>(bins.front().n);
  LineFit best;
  double best_vs = v_min;
  bool first = true;
  for (int j = 0; j <= 200; ++j) {
    const double vs = v_min * std::pow(v_hi / v_min, j / 200.0);
    const LineFit f = FitFor(bins, vs);
    if (first || f.sse < best.sse) best = f, best_vs = vs, first = false;
  }
  out.samples = points.size();
  out.coulomb_N = best.c;
  // Most of a Stribeck drop may lie below the slowest sliding speed, unseen by the bins; the stuck
  // intervals' breakaway force still shows its size.
  out.stribeck_drop_N = std::max(best.d + 2.0 * best.d_se, breakaway_N - best.c);
  out.stribeck_velocity_m_s = best_vs;
  std::vector<double> accel;
  for (const Point& p : points)
    if (p.speed < 3.0 * best_vs) accel.push_back(p.accel);
  if (accel.empty())
    for (const Point& p : points) accel.push_back(p.accel);
  out.acceleration_m_s2 = Quantile(accel, 0.99);
  out.rate_N_per_s = out.stribeck_drop_N * std::sqrt(2.0 / std::exp(1.0)) / best_vs * out.acceleration_m_s2;
  return out;
}

}  // namespace pneumo::identify::detail
