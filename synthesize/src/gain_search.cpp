// The gain search over (alpha_m, alpha_M, lambda) on the certified gain model, as a smooth NLP in
// z = (alpha_m, alpha_M, lambda, c, w): c >= every chord line of C(lambda), w >= every chord line
// of U(lambda) (see synthesize.hpp), eq. 18 with the margin on c, and w + Q alpha_M <= u_max.
// A dense scan of lambda decides feasibility and gives the common starting point.
#include <algorithm>
#include <cmath>
#include <limits>

#include "nlp.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/synthesize/synthesize.hpp"

namespace pneumo::synthesize {
namespace {

struct Line {
  double value, slope, at;  // value + slope (lambda - at)
  double operator()(double lambda) const { return value + slope * (lambda - at); }
};

std::vector<Line> Chords(const std::vector<double>& lambda, const std::vector<double>& y) {
  std::vector<Line> lines;
  if (lambda.size() == 1) return {{y[0], 0.0, lambda[0]}};
  for (std::size_t i = 0; i + 1 < lambda.size(); ++i)
    lines.push_back({y[i], (y[i + 1] - y[i]) / (lambda[i + 1] - lambda[i]), lambda[i]});
  return lines;
}

double Envelope(const std::vector<Line>& lines, double lambda) {
  double v = -std::numeric_limits<double>::infinity();
  for (const Line& l : lines) v = std::max(v, l(lambda));
  return v;
}

double ObjectiveOf(Objective objective, double c, double alpha_M, double lambda, double K_M,
                   double tau) {
  return objective == Objective::kAccuracy ? (c + K_M * alpha_M) * tau * tau / lambda : alpha_M;
}

}  // namespace

void MinimalAlphas(double C, double K_m, double K_M, double margin, double* alpha_m,
                   double* alpha_M) {
  *alpha_m = (1.0 + margin) * C / K_m;
  *alpha_M = ((1.0 + margin) * (K_M * *alpha_m + C) + C) / K_m;
}

GainSearchResult SearchGains(const GainModel& gm, const GainSearchOptions& o) {
  PNEUMO_THROW_UNLESS(!gm.lambda_per_s.empty() && gm.lambda_per_s.size() == gm.C.size() &&
                          gm.C.size() == gm.U.size(),
                      "SearchGains: the grid, C and U must have the same non-zero size");
  PNEUMO_THROW_UNLESS(gm.K_m > 0.0 && gm.K_M >= gm.K_m, "SearchGains: need 0 < K_m <= K_M");
  GainSearchResult result;
  for (double v : gm.C)
    if (!std::isfinite(v)) return result.status = "C is not bounded on the domain", result;
  for (double v : gm.U)
    if (!std::isfinite(v)) return result.status = "u_peak is not bounded on the domain", result;
  const std::vector<Line> c_lines = Chords(gm.lambda_per_s, gm.C);
  const std::vector<Line> u_lines = Chords(gm.lambda_per_s, gm.U);
  const double lam0 = gm.lambda_per_s.front(), lam1 = gm.lambda_per_s.back();
  const double m = o.condition_margin, tau = o.sample_time_s;

  // Dense scan: feasibility, the feasible lambda range and the best point.
  constexpr int kScan = 2000;
  double best = std::numeric_limits<double>::infinity(), best_lambda = 0.0;
  double feasible_lo = std::numeric_limits<double>::infinity(), feasible_hi = -feasible_lo;
  for (int i = 0; i <= kScan; ++i) {
    const double lambda = lam0 + (lam1 - lam0) * i / kScan;
    const double C = std::max(0.0, Envelope(c_lines, lambda));
    double am, aM;
    MinimalAlphas(C, gm.K_m, gm.K_M, m, &am, &aM);
    if (Envelope(u_lines, lambda) + gm.Q * aM > o.u_max_V) continue;
    feasible_lo = std::min(feasible_lo, lambda);
    feasible_hi = std::max(feasible_hi, lambda);
    const double f = ObjectiveOf(o.objective, C, aM, lambda, gm.K_M, tau);
    if (f < best) best = f, best_lambda = lambda;
  }
  if (!std::isfinite(best)) {
    result.status = "no lambda in the grid's range meets eq. 18 and |u| <= u_max";
    return result;
  }
  result.feasible = true;

  // The NLP, scaled so that every variable and constraint is O(1).
  const double sc = std::max(1.0, *std::max_element(gm.C.begin(), gm.C.end()));
  const double sa = sc / gm.K_m, sl = lam1, su = o.u_max_V;
  const double scale[5] = {sa, sa, sl, sc, su};
  detail::Nlp nlp;
  nlp.n = 5;
  nlp.m = static_cast<int>(c_lines.size() + u_lines.size()) + 3;
  {  // start at the middle of the feasible lambda range with the minimal alphas there
    const double lambda = 0.5 * (feasible_lo + feasible_hi);
    const double C = std::max(0.0, Envelope(c_lines, lambda));
    double am, aM;
    MinimalAlphas(C, gm.K_m, gm.K_M, m, &am, &aM);
    nlp.x0 = {am / sa, aM / sa, lambda / sl, C / sc, Envelope(u_lines, lambda) / su};
  }
  nlp.lo = {0.0, 0.0, lam0 / sl, 0.0, -1e3};
  nlp.hi = {1e4, 1e4, lam1 / sl, 1e4, 1e3};
  const double f_ref = ObjectiveOf(o.objective, sc, sa, lam1, gm.K_M, tau);
  const Objective objective = o.objective;
  const double K_M = gm.K_M, K_m = gm.K_m, Q = gm.Q, u_max = o.u_max_V;
  nlp.f = [=](const double* z, double* grad) {
    const double am = z[0] * sa, aM = z[1] * sa, lambda = z[2] * sl, c = z[3] * sc;
    (void)am;
    if (objective == Objective::kAccuracy) {
      const double k = tau * tau / f_ref;
      if (grad) {
        grad[0] = 0.0;
        grad[1] = k * K_M / lambda * sa;
        grad[2] = -k * (c + K_M * aM) / (lambda * lambda) * sl;
        grad[3] = k / lambda * sc;
        grad[4] = 0.0;
      }
      return k * (c + K_M * aM) / lambda;
    }
    if (grad) {
      std::fill(grad, grad + 5, 0.0);
      grad[1] = sa / f_ref;
    }
    return aM / f_ref;
  };
  nlp.g = [=](const double* z, double* g, double* jac) {
    const double am = z[0] * sa, aM = z[1] * sa, lambda = z[2] * sl, c = z[3] * sc, w = z[4] * su;
    // Unscaled gradients d g / d (am, aM, lambda, c, w); each row is then divided by its scale
    // and multiplied by the variable scales.
    int row = 0;
    auto put = [&](double value, double row_scale, std::array<double, 5> d) {
      g[row] = value / row_scale;
      if (jac)
        for (int i = 0; i < 5; ++i) jac[row * 5 + i] = d[i] * scale[i] / row_scale;
      ++row;
    };
    for (const Line& l : c_lines) put(l(lambda) - c, sc, {0, 0, l.slope, -1, 0});
    for (const Line& l : u_lines) put(l(lambda) - w, su, {0, 0, l.slope, 0, -1});
    put((1 + m) * c - K_m * am, sc, {-K_m, 0, 0, 1 + m, 0});
    put((1 + m) * (K_M * am + c) + c - K_m * aM, sc, {(1 + m) * K_M, -K_m, 0, 2 + m, 0});
    put(w + Q * aM - u_max, su, {0, Q, 0, 0, 1});
  };
  const detail::NlpResult r = detail::Solve(nlp, o.solver);
  result.status = r.status;
  result.iterations = r.iterations;
  result.converged = r.success;
  // Accept the solver's point only if it meets the constraints; else the scan's best point.
  std::vector<double> g(static_cast<std::size_t>(nlp.m));
  nlp.g(r.x.data(), g.data(), nullptr);
  const bool ok = std::all_of(g.begin(), g.end(), [](double v) { return v <= 1e-7; });
  if (r.success && ok) {
    result.alpha_m = r.x[0] * sa;
    result.alpha_M = r.x[1] * sa;
    result.lambda_per_s = r.x[2] * sl;
    // Rounded outwards onto the constraints (the solver meets them to ~1e-9 only).
    const double C = std::max(0.0, Envelope(c_lines, result.lambda_per_s));
    double am, aM;
    MinimalAlphas(C, gm.K_m, gm.K_M, m, &am, &aM);
    result.alpha_m = std::max(result.alpha_m, am);
    result.alpha_M = std::max(result.alpha_M, aM);
    result.objective = ObjectiveOf(o.objective, C, result.alpha_M, result.lambda_per_s, gm.K_M, tau);
  } else {
    result.converged = false;
    result.status += "; solver point rejected, using the scan's best";
    result.lambda_per_s = best_lambda;
    const double C = std::max(0.0, Envelope(c_lines, best_lambda));
    MinimalAlphas(C, gm.K_m, gm.K_M, m, &result.alpha_m, &result.alpha_M);
    result.objective = best;
  }
  return result;
}

}  // namespace pneumo::synthesize
