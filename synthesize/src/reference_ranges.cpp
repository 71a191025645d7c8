#include "reference_ranges.hpp"

#include <algorithm>
#include <cmath>

namespace pneumo::synthesize::detail {
namespace {

void Include(Range* r, double x) {
  r->lo = std::min(r->lo, x);
  r->hi = std::max(r->hi, x);
}

void Widen(Range* r, double floor) {
  const double pad = 0.01 * std::max(std::abs(r->lo), std::abs(r->hi)) + floor;
  r->lo -= pad;
  r->hi += pad;
}

}  // namespace

ReferenceRanges RangesOf(const model::Trajectory& trajectory, double t0_s, double t1_s) {
  const model::ReferencePoint first = trajectory.At(t0_s);
  ReferenceRanges r{{first.y_m, first.y_m},
                    {first.dy_m_s, first.dy_m_s},
                    {first.ddy_m_s2, first.ddy_m_s2},
                    {first.dddy_m_s3, first.dddy_m_s3}};
  constexpr double kStep = 5.0e-4;
  const int n = std::max(1, static_cast<int>(std::ceil((t1_s - t0_s) / kStep)));
  for (int i = 1; i <= n; ++i) {
    const double t = std::min(t1_s, t0_s + i * kStep);
    const model::ReferencePoint p = trajectory.At(t);
    Include(&r.y, p.y_m);
    Include(&r.dy, p.dy_m_s);
    Include(&r.ddy, p.ddy_m_s2);
    Include(&r.dddy, p.dddy_m_s3);
  }
  Widen(&r.y, 1e-6);
  Widen(&r.dy, 1e-6);
  Widen(&r.ddy, 1e-6);
  Widen(&r.dddy, 1e-6);
  return r;
}

}  // namespace pneumo::synthesize::detail
