#include "equation_error.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "simulate.hpp"

namespace pneumo::identify::detail {
namespace {

constexpr int kEdge = 6;  // samples skipped at each end (smoothing edge effects)

// Normal-equation pieces of one chamber's rows  x . beta = A / k + B  (weighted).
struct Normal {
  Eigen::MatrixXd G;
  Eigen::VectorXd XA, XB;
  double AA{}, AB{}, BB{};
  double rows{};
  explicit Normal(int n = 0) : G(Eigen::MatrixXd::Zero(n, n)), XA(Eigen::VectorXd::Zero(n)),
                               XB(Eigen::VectorXd::Zero(n)) {}
  void Add(const Eigen::VectorXd& x, double A, double B) {
    G.selfadjointView<Eigen::Lower>().rankUpdate(x);
    XA += A * x, XB += B * x;
    AA += A * A, AB += A * B, BB += B * B, rows += 1.0;
  }
  Normal& operator+=(const Normal& o) {
    G += o.G, XA += o.XA, XB += o.XB, AA += o.AA, AB += o.AB, BB += o.BB, rows += o.rows;
    return *this;
  }
  Normal operator-(const Normal& o) const {
    Normal r = *this;
    r.G -= o.G, r.XA -= o.XA, r.XB -= o.XB, r.AA -= o.AA, r.AB -= o.AB, r.BB -= o.BB;
    r.rows -= o.rows;
    return r;
  }
};

Eigen::MatrixXd Full(const Eigen::MatrixXd& lower) {
  Eigen::MatrixXd g = lower.selfadjointView<Eigen::Lower>();
  return g;
}

struct Solved {
  double k{};
  Eigen::VectorXd beta[2];
};

// Minimizes the two chambers' RSS over k in [1, 1.4]: with b(k) = XA / k + XB the RSS is a
// quadratic in 1/k, so the optimum is closed form and clamping it is exact.
Solved Solve(const Normal train[2]) {
  double c2 = 0.0, c1 = 0.0;
  Eigen::VectorXd gA[2], gB[2];
  Eigen::LDLT<Eigen::MatrixXd> ldlt[2];
  for (int c = 0; c < 2; ++c) {
    Eigen::MatrixXd G = Full(train[c].G);
    const double ridge = 1e-12 * std::max(G.trace() / double(G.rows()), 1e-300);
    G.diagonal().array() += ridge;
    ldlt[c].compute(G);
    gA[c] = ldlt[c].solve(train[c].XA);
    gB[c] = ldlt[c].solve(train[c].XB);
    c2 += train[c].AA - train[c].XA.dot(gA[c]);
    c1 += train[c].AB - train[c].XA.dot(gB[c]);
  }
  Solved s;
  const double inv_k = c2 > 0.0 ? -c1 / c2 : 1.0 / 1.2;
  s.k = std::clamp(inv_k > 0.0 ? 1.0 / inv_k : 1.4, 1.0, 1.4);
  for (int c = 0; c < 2; ++c) s.beta[c] = gA[c] / s.k + gB[c];
  return s;
}

double Rss(const Normal& n, const Eigen::VectorXd& beta, double k) {
  const Eigen::VectorXd b = n.XA / k + n.XB;
  const double tt = n.AA / (k * k) + 2.0 * n.AB / k + n.BB;
  return std::max(0.0, tt - 2.0 * beta.dot(b) + beta.dot(Full(n.G) * beta));
}

struct RowBuilder {
  const model::Model* m;
  const Scaling* s;
  bool free_v0;
  int degree;
  int columns() const { return 3 * (degree + 1) + (free_v0 ? 1 : 0); }

  // Basis of q / q_scale for the valve's own input w at pressure p.
  void Basis(double w, double p, Eigen::VectorXd* x) const {
    const int n = degree + 1;
    x->setZero(columns());
    const double z = s->z(p);
    double power = 1.0;
    for (int j = 0; j < n; ++j, power *= z) {
      (*x)(j) = power;
      if (w >= 0.0) (*x)(n + j) = w / s->u_scale_V * power;
      else (*x)(2 * n + j) = w / s->u_scale_V * power;
    }
  }

  // One sample interval [t_i, t_i+1] of chamber c, where u is held: the mean rate
  // (p_i+1 - p_i) / h against the regressors at the midpoint (derivatives smoothed across the
  // input's steps would smear them):
  //   rT q - (V0/k) dp = V dp / k -+ S p v,
  // divided by rT q_scale and weighted by V_mid / V (the rate's noise is what the row's error
  // mostly is).
  void Add(const PreparedLog& log, std::size_t i, int c, Normal* out) const {
    const auto& g = m->geometry;
    const model::RigLog& L = *log.log;
    const double S = c == 0 ? g.area_P_m2 : g.area_N_m2;
    const double V0 = c == 0 ? g.dead_volume_P_m3 : g.dead_volume_N_m3;
    const double y = 0.5 * (L.y_m[i] + L.y_m[i + 1]);
    const double v = 0.5 * (log.v[i] + log.v[i + 1]);
    const double stroke_part = c == 0 ? 0.5 * g.stroke_m + y : 0.5 * g.stroke_m - y;
    const auto& ps = c == 0 ? log.p_P : log.p_N;
    const auto& pr = c == 0 ? L.p_P_Pa : L.p_N_Pa;
    const double p = 0.5 * (ps[i] + ps[i + 1]);
    const double dp = (pr[i + 1] - pr[i]) / (L.t_s[i + 1] - L.t_s[i]);
    const double w = c == 0 ? L.u_V[i] : -L.u_V[i];
    const double rTq = m->gas.r_J_per_kg_K * m->gas.temperature_K * s->q_scale_kg_per_s;
    const double V_geom = S * stroke_part;
    const double weight = (S * 0.5 * g.stroke_m + V0) / std::max(V_geom + V0, 1e-3 * S * g.stroke_m);
    Eigen::VectorXd x;
    Basis(w, p, &x);
    if (free_v0) x(columns() - 1) = -dp * S * g.stroke_m / rTq;
    const double A = (free_v0 ? V_geom : V_geom + V0) * dp / rTq;
    const double B = (c == 0 ? 1.0 : -1.0) * S * p * v / rTq;
    out->Add(weight * x, weight * A, weight * B);
  }
};

}  // namespace

EquationErrorResult FitEquationError(const std::vector<PreparedLog>& logs,
                                     const std::vector<BenchData>& bench,
                                     const model::Model& initial, double u_scale_V,
                                     const IdentifyOptions& options) {
  EquationErrorResult result;
  const int folds = std::max(2, options.cv_folds);
  const int dmin = options.flow_degree > 0 ? options.flow_degree : 1;
  const int dmax = options.flow_degree > 0 ? options.flow_degree : options.max_flow_degree;
  result.cv_rms.assign(static_cast<std::size_t>(dmax), std::nan(""));

  auto build_logs = [&](int degree, std::vector<Normal> fold_normals[2]) {
    const Scaling s = MakeScaling(initial, u_scale_V, degree);
    const RowBuilder rows{&initial, &s, (options.dead_volumes == DeadVolumes::kFree), degree};
    for (int c = 0; c < 2; ++c) fold_normals[c].assign(folds, Normal(rows.columns()));
    for (const auto& log : logs) {
      if (log.n <= 2 * kEdge) continue;
      const std::size_t usable = log.n - 2 * kEdge;
      for (std::size_t i = kEdge; i + kEdge < log.n; ++i) {
        const auto f = std::min<std::size_t>(folds - 1, (i - kEdge) * folds / usable);
        for (int c = 0; c < 2; ++c) rows.Add(log, i, c, &fold_normals[c][f]);
      }
    }
  };
  // Bench rows weighted so that a residual of the bench's sigma counts like a log row of
  // `bench_weight` (the logs' residual RMS).
  auto build_bench = [&](int degree, Normal bench_normal[2], double bench_weight) {
    const Scaling s = MakeScaling(initial, u_scale_V, degree);
    const RowBuilder rows{&initial, &s, (options.dead_volumes == DeadVolumes::kFree), degree};
    for (int c = 0; c < 2; ++c) bench_normal[c] = Normal(rows.columns());
    Eigen::VectorXd x;
    for (const auto& b : bench) {
      for (std::size_t i = 0; i < b.w_V.size(); ++i) {
        rows.Basis(b.w_V[i], b.p_Pa[i], &x);
        const double weight = bench_weight * s.q_scale_kg_per_s / b.sigma_kg_per_s;
        bench_normal[b.chamber].Add(weight * x, 0.0, weight * b.qm_kg_per_s[i] / s.q_scale_kg_per_s);
      }
    }
  };

  // The degree is chosen by what the fit is for, simulation: each fold's equation-error flows
  // drive the pressure equations (measured u, y, v) over the whole log, and the pressure error
  // is scored on that fold's samples only. (The equation error itself is dominated by the
  // derivatives' noise, which every degree fits equally badly, and does not see the flow
  // curvature that the simulated pressures need.)
  std::vector<double> priors;
  for (const auto& log : logs) priors.push_back(log.mass_prior_kg);
  double total_rows = 0.0;
  for (int degree = dmin; degree <= dmax; ++degree) {
    std::vector<Normal> fn[2];
    Normal bn[2];
    build_logs(degree, fn);
    Normal total[2] = {Normal(int(fn[0][0].G.rows())), Normal(int(fn[0][0].G.rows()))};
    for (int c = 0; c < 2; ++c)
      for (const auto& f : fn[c]) total[c] += f;
    total_rows = total[0].rows + total[1].rows;
    if (dmin == dmax) break;  // nothing to choose
    // Each fold is fitted as the final model is: its logs' rows and the whole bench, weighted
    // as below (the bench is static and always there; without it a fold's flows extrapolate
    // freely outside the pressures it saw, and the score says more about that than the degree).
    if (!bench.empty()) {
      const Solved all = Solve(total);
      const double rms = std::sqrt((Rss(total[0], all.beta[0], all.k) + Rss(total[1], all.beta[1], all.k)) /
                                   std::max(total_rows, 1.0));
      build_bench(degree, bn, rms);
    }
    const Scaling s = MakeScaling(initial, u_scale_V, degree);
    const int n = degree + 1;
    double test_sse = 0.0, test_count = 0.0;
    std::vector<double> sim_P, sim_N;
    for (int f = 0; f < folds; ++f) {
      Normal train[2] = {total[0] - fn[0][f], total[1] - fn[1][f]};
      if (!bench.empty())
        for (int c = 0; c < 2; ++c) train[c] += bn[c];
      const Solved sol = Solve(train);
      Parameters p = ParametersOf(initial, s, logs.size());
      p.k = sol.k;
      for (int c = 0; c < 2; ++c) {
        p.flow[c].assign(sol.beta[c].data(), sol.beta[c].data() + 3 * n);
        if ((options.dead_volumes == DeadVolumes::kFree))
          p.dead_volume[c] = std::clamp(sol.beta[c](3 * n) * sol.k, 1e-3, 10.0);
      }
      const model::Model fold_model = ModelOf(initial, s, p, priors);
      for (const auto& log : logs) {
        if (log.n <= 2 * kEdge) continue;
        SimulateDrivenPressures(fold_model, log, options.integration_step_s, &sim_P, &sim_N);
        const std::size_t usable = log.n - 2 * kEdge;
        for (std::size_t i = kEdge; i + kEdge < log.n; ++i) {
          if (std::min<std::size_t>(folds - 1, (i - kEdge) * folds / usable) != std::size_t(f))
            continue;
          const double eP = sim_P[i] - log.log->p_P_Pa[i], eN = sim_N[i] - log.log->p_N_Pa[i];
          test_sse += eP * eP + eN * eN;
          test_count += 2.0;
        }
      }
    }
    const double rms = std::sqrt(test_sse / std::max(test_count, 1.0));
    result.cv_rms[degree - 1] = std::isfinite(rms) ? rms : 1e300;
  }
  if (total_rows < 10.0) {
    result.message = "equation error: too few usable samples";
    return result;
  }
  double best = 1e300;
  for (int d = dmin; d <= dmax; ++d) best = std::min(best, result.cv_rms[d - 1]);
  result.degree = dmax;
  for (int d = dmin; d <= dmax; ++d)
    if (result.cv_rms[d - 1] <= (1.0 + options.degree_tolerance) * best) {
      result.degree = d;
      break;
    }

  // Final fit at the chosen degree: logs first, then with the bench rows weighted so that a
  // bench residual of its stated sigma counts like a log row of the logs' residual RMS.
  const Scaling s = MakeScaling(initial, u_scale_V, result.degree);
  std::vector<Normal> fn[2];
  Normal bn[2];
  build_logs(result.degree, fn);
  Normal total[2] = {Normal(int(fn[0][0].G.rows())), Normal(int(fn[0][0].G.rows()))};
  for (int c = 0; c < 2; ++c)
    for (const auto& f : fn[c]) total[c] += f;
  Solved sol = Solve(total);
  result.rms = std::sqrt((Rss(total[0], sol.beta[0], sol.k) + Rss(total[1], sol.beta[1], sol.k)) /
                         total_rows);
  if (!bench.empty()) {
    build_bench(result.degree, bn, result.rms);
    Normal with[2] = {total[0], total[1]};
    for (int c = 0; c < 2; ++c) with[c] += bn[c];
    sol = Solve(with);
  }

  Parameters& p = result.parameters;
  p = ParametersOf(initial, s, logs.size());
  p.k = sol.k;
  const int n = result.degree + 1;
  for (int c = 0; c < 2; ++c) {
    p.flow[c].assign(sol.beta[c].data(), sol.beta[c].data() + 3 * n);
    if ((options.dead_volumes == DeadVolumes::kFree))
      p.dead_volume[c] = std::clamp(sol.beta[c](3 * n) * sol.k, 1e-3, 10.0);
  }

  // Mechanics: M a + b v + F_dry sgn v = S_P p_P - S_N p_N - F_ext on sliding samples, one mass
  // per log, b and F shared; then each log alone for the spread of b and F.
  const auto& g = initial.geometry;
  const std::size_t L = logs.size();
  auto mechanics = [&](const std::vector<std::size_t>& which, Eigen::VectorXd* sol_out) {
    const int cols = int(which.size()) + 2;
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(cols, cols);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(cols);
    Eigen::VectorXd x(cols);
    for (std::size_t li = 0; li < which.size(); ++li) {
      const PreparedLog& log = logs[which[li]];
      for (std::size_t i = kEdge; i + kEdge < log.n; ++i) {
        if (log.mode[i] == IntervalMode::kSlow || log.mode[i - 1] == IntervalMode::kSlow) continue;
        x.setZero();
        x(int(li)) = log.mass_prior_kg * log.a[i] / s.force_scale_N;
        x(cols - 2) = log.v[i] / s.velocity_scale_m_s;
        x(cols - 1) = log.v[i] > 0.0 ? 1.0 : -1.0;
        const double drive = (g.area_P_m2 * log.p_P[i] - g.area_N_m2 * log.p_N[i] -
                              initial.mechanics.external_force_N) / s.force_scale_N;
        G.selfadjointView<Eigen::Lower>().rankUpdate(x);
        r += drive * x;
      }
    }
    Eigen::MatrixXd full = Full(G);
    full.diagonal().array() += 1e-12 * std::max(full.trace() / cols, 1e-300);
    *sol_out = full.ldlt().solve(r);
  };
  std::vector<std::size_t> all(L);
  for (std::size_t l = 0; l < L; ++l) all[l] = l;
  Eigen::VectorXd m;
  mechanics(all, &m);
  for (std::size_t l = 0; l < L; ++l) p.mass[l] = std::clamp(m(int(l)), 0.05, 20.0);
  p.mechanics[0] = std::max(m(int(L)), 1e-4);
  p.mechanics[1] = std::max(m(int(L) + 1), 1e-4);
  for (std::size_t l = 0; l < L; ++l) {
    Eigen::VectorXd one;
    mechanics({l}, &one);
    result.viscous_per_log.push_back(one(1) * s.force_scale_N / s.velocity_scale_m_s);
    result.dry_friction_per_log.push_back(one(2) * s.force_scale_N);
  }
  result.ok = std::isfinite(p.k) && std::isfinite(p.mechanics[0]) && std::isfinite(p.mechanics[1]);
  if (!result.ok) result.message = "equation error: the linear least squares is singular";
  return result;
}

double EquationErrorMass(const PreparedLog& log, const model::Model& m) {
  const auto& g = m.geometry;
  double num = 0.0, den = 0.0;
  for (std::size_t i = kEdge; i + kEdge < log.n; ++i) {
    if (log.mode[i] == IntervalMode::kSlow || log.mode[i - 1] == IntervalMode::kSlow) continue;
    const double force = g.area_P_m2 * log.p_P[i] - g.area_N_m2 * log.p_N[i] -
                         m.mechanics.external_force_N - m.mechanics.viscous_N_s_per_m * log.v[i] -
                         m.mechanics.dry_friction_N * (log.v[i] > 0.0 ? 1.0 : -1.0);
    num += force * log.a[i];
    den += log.a[i] * log.a[i];
  }
  return den > 0.0 ? num / den : m.mechanics.mass_kg;
}

}  // namespace pneumo::identify::detail
