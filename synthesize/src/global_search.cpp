// The lower side: NLopt's GN_DIRECT_L (a deterministic global search) over each domain box in
// normalized coordinates, then a local LN_BOBYQA polish from the best point found.
#include <nlopt.hpp>

#include <algorithm>
#include <vector>

#include "search.hpp"

namespace pneumo::synthesize::detail {
namespace {

struct Scaled {
  const std::function<double(const Vars<double>&)>* value;
  const PointBox* box;
  std::vector<int> dims;  // dimensions of non-zero width
  Vars<double> Point(const std::vector<double>& z) const {
    Vars<double> x = Midpoint(*box);
    for (std::size_t i = 0; i < dims.size(); ++i) {
      const auto& r = (*box)[dims[i]];
      x[dims[i]] = std::clamp(r[0] + z[i] * (r[1] - r[0]), r[0], r[1]);
    }
    return x;
  }
};

double Objective(const std::vector<double>& z, std::vector<double>& /*grad*/, void* data) {
  const auto* s = static_cast<const Scaled*>(data);
  const double v = (*s->value)(s->Point(z));
  return std::isfinite(v) ? v : -1e300;
}

void Run(nlopt::algorithm algorithm, const Scaled& scaled, int evaluations,
         std::vector<double>* z, MaximizeResult* best) {
  const unsigned n = static_cast<unsigned>(scaled.dims.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_max_objective(Objective, const_cast<Scaled*>(&scaled));
  opt.set_maxeval(evaluations);
  opt.set_xtol_rel(1e-10);
  double f = -1e300;
  try {
    opt.optimize(*z, f);
  } catch (const std::exception&) {
    // NLopt reports a roundoff-limited or forced stop as an exception; *z holds the best point.
    f = Objective(*z, *z, const_cast<Scaled*>(&scaled));
  }
  if (f > best->lower) {
    best->lower = f;
    best->argmax = scaled.Point(*z);
  }
}

}  // namespace

MaximizeResult GlobalMaximize(const std::function<double(const Vars<double>&)>& value,
                              const std::vector<PointBox>& boxes, int evaluations_per_box) {
  MaximizeResult best;
  for (const PointBox& box : boxes) {
    Scaled scaled{&value, &box, {}};
    for (int d = 0; d < kDims; ++d)
      if (box[d][1] > box[d][0]) scaled.dims.push_back(d);
    const Vars<double> mid = Midpoint(box);
    const double v = value(mid);
    if (v > best.lower) best.lower = v, best.argmax = mid;
    if (scaled.dims.empty()) continue;
    std::vector<double> z(scaled.dims.size(), 0.5);
    MaximizeResult local;
    Run(nlopt::GN_DIRECT_L, scaled, evaluations_per_box, &z, &local);
    Run(nlopt::LN_BOBYQA, scaled, std::max(50, evaluations_per_box / 4), &z, &local);
    if (local.lower > best.lower) best = local;
  }
  return best;
}

}  // namespace pneumo::synthesize::detail
