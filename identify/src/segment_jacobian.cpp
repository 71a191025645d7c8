#include "segment_jacobian.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace pneumo::identify::detail {
namespace {

// Local columns: start state, k, flow P, flow N, dead volumes, then (sliding) b, F_dry, mass,
// then the valves' lag when fitted: at most 4 + 1 + 2 * 3 * 6 + 2 + 3 + 1 = 47.
constexpr int kMaxColumns = 48;
using Row = std::array<double, kMaxColumns>;

struct Layout {
  int d{}, k{}, flow[2]{}, dead{}, mech{}, mass{}, lag{-1}, width{};
};

Layout LayoutOf(const SegmentCost& f) {
  Layout l;
  const int n = f.s->degree + 1;
  l.d = f.seg.state_size();
  l.k = l.d;
  l.flow[0] = l.k + 1;
  l.flow[1] = l.flow[0] + 3 * n;
  l.dead = l.flow[1] + 3 * n;
  l.mech = l.dead + 2;
  l.mass = l.mech + 2;
  l.width = f.seg.sliding() ? l.mass + 1 : l.mech;
  if (f.raw_u != nullptr) l.lag = l.width++;
  return l;
}

// The segment's parameters as SI values, fixed for one evaluation.
struct Model {
  int n{};
  double k{}, R{}, S[2]{}, L{}, V0[2]{};
  const double* theta_flow[2]{};
  double part_scale[3]{};
  double p_mid{}, inv_half{};
  double b{}, F{}, M{}, theta_M{}, b_per_theta{}, F_per_theta{}, F_ext{};
};

// Writes dx/dt at x (v, y driven for slow segments) into `rate`; with `K`, also
// d(dx/dt)/d theta = F_x S + F_theta into K (rows 0..d-1, columns 0..width-1). `du_dlag`: the
// input's slope in the lag parameter (when fitted).
void Rate(const Model& m, const Layout& lay, bool sliding, double u, double du_dlag, const double* x,
          double v_drive, double y_drive, const Row* S, double* rate, Row* K) {
  const double v = sliding ? x[2] : v_drive;
  const double y = sliding ? x[3] : y_drive;
  const int W = lay.width;
  double dfdv[2], dfdy[2];
  for (int c = 0; c < 2; ++c) {
    const double p = x[c];
    const double sign = c == 0 ? 1.0 : -1.0;
    const double w = sign * u;
    const int part = w >= 0.0 ? kPsiPos : kPsiNeg;
    const double z = (p - m.p_mid) * m.inv_half;
    const double* th = m.theta_flow[c];
    std::array<double, kMaxCoefficients> zp{};
    double phi = 0.0, psi = 0.0, dphi = 0.0, dpsi = 0.0, power = 1.0;
    for (int j = 0; j < m.n; ++j) {
      zp[j] = power;
      phi += th[kPhi * m.n + j] * power;
      psi += th[part * m.n + j] * power;
      if (j + 1 < m.n) {
        dphi += th[kPhi * m.n + j + 1] * double(j + 1) * power;
        dpsi += th[part * m.n + j + 1] * double(j + 1) * power;
      }
      power *= z;
    }
    const double q = m.part_scale[kPhi] * phi + m.part_scale[part] * psi * w;
    const double dq_dp =
        (m.part_scale[kPhi] * dphi + m.part_scale[part] * dpsi * w) * m.inv_half;
    const double V = m.V0[c] + m.S[c] * (0.5 * m.L + sign * y);
    const double kR_V = m.k * m.R / V;
    const double f = kR_V * (q - sign * m.S[c] * p * v / m.R);
    rate[c] = f;
    if (K == nullptr) continue;
    const double dfdp = kR_V * (dq_dp - sign * m.S[c] * v / m.R);
    dfdv[c] = -sign * m.k * m.S[c] * p / V;
    dfdy[c] = -f * sign * m.S[c] / V;
    Row& r = K[c];
    const Row& s = S[c];
    if (sliding) {
      const Row& sv = S[2];
      const Row& sy = S[3];
      for (int j = 0; j < W; ++j) r[j] = dfdp * s[j] + dfdv[c] * sv[j] + dfdy[c] * sy[j];
    } else {
      for (int j = 0; j < W; ++j) r[j] = dfdp * s[j];
    }
    r[lay.k] += f / m.k;
    r[lay.dead + c] -= f / V * m.S[c] * m.L;
    const int off = lay.flow[c];
    for (int j = 0; j < m.n; ++j) {
      r[off + kPhi * m.n + j] += kR_V * m.part_scale[kPhi] * zp[j];
      r[off + part * m.n + j] += kR_V * m.part_scale[part] * zp[j] * w;
    }
    if (lay.lag >= 0) r[lay.lag] += kR_V * m.part_scale[part] * psi * sign * du_dlag;
  }
  if (!sliding) return;
  const double force = m.S[0] * x[0] - m.S[1] * x[1] - m.b * v - m.F - m.F_ext;
  rate[2] = force / m.M;
  rate[3] = v;
  if (K == nullptr) return;
  const double a0 = m.S[0] / m.M, a1 = -m.S[1] / m.M, a2 = -m.b / m.M;
  for (int j = 0; j < W; ++j) {
    K[2][j] = a0 * S[0][j] + a1 * S[1][j] + a2 * S[2][j];
    K[3][j] = S[2][j];
  }
  K[2][lay.mech] -= v * m.b_per_theta / m.M;
  K[2][lay.mech + 1] -= m.F_per_theta / m.M;
  K[2][lay.mass] -= rate[2] / m.theta_M;
}

}  // namespace

SegmentJacobianCost::SegmentJacobianCost(const SegmentCost* f, const std::vector<int>& sizes)
    : f_(f) {
  for (int size : sizes) mutable_parameter_block_sizes()->push_back(size);
  set_num_residuals(f->num_residuals());
}

bool SegmentJacobianCost::Evaluate(double const* const* p, double* residuals,
                                   double** jacobians) const {
  const SegmentCost& f = *f_;
  const Scaling& s = *f.s;
  const Layout lay = LayoutOf(f);
  const bool sliding = f.seg.sliding();
  const auto& g = f.m->geometry;
  Model m;
  m.n = s.degree + 1;
  m.k = p[1][0];
  m.R = f.m->gas.r_J_per_kg_K * f.m->gas.temperature_K;
  m.S[0] = g.area_P_m2, m.S[1] = g.area_N_m2, m.L = g.stroke_m;
  for (int c = 0; c < 2; ++c) {
    m.V0[c] = p[4][c] * m.S[c] * m.L;
    m.theta_flow[c] = p[2 + c];
  }
  for (int part = 0; part < 3; ++part) m.part_scale[part] = s.part_scale(part);
  m.p_mid = s.p_mid_Pa, m.inv_half = 1.0 / s.p_half_Pa;
  m.F_ext = f.m->mechanics.external_force_N;
  if (sliding) {
    m.b_per_theta = s.force_scale_N / s.velocity_scale_m_s;
    m.F_per_theta = s.force_scale_N * (f.seg.mode == IntervalMode::kForward ? 1.0 : -1.0);
    m.b = p[5][0] * m.b_per_theta;
    m.F = p[5][1] * m.F_per_theta;
    m.theta_M = p[6][0];
    m.M = p[6][0] * f.mass_prior_kg;
  }
  const bool jac = jacobians != nullptr;
  const int d = lay.d, W = lay.width;
  double x[4] = {p[0][0], p[0][1], sliding ? p[0][2] : 0.0, sliding ? p[0][3] : 0.0};
  Row S[4], Ss[4], K[4], acc[4];
  if (jac)
    for (int c = 0; c < d; ++c) {
      std::fill(S[c].begin(), S[c].begin() + W, 0.0);
      S[c][c] = 1.0;
    }

  // Jacobian rows: `factor` times the sensitivity row of state `c` over the segment's blocks,
  // and `next_factor` on component `c` of the next state's block (continuity only).
  const int nblocks = static_cast<int>(parameter_block_sizes().size());
  const int lag_block = f.raw_u != nullptr ? f.lag_block() : -1;
  const int next_block = f.next_size > 0 ? (sliding ? 7 : 5) : -1;
  const int offsets[7] = {0, lay.k, lay.flow[0], lay.flow[1], lay.dead, lay.mech, lay.mass};
  auto write_row = [&](int row, int c, double factor, double next_factor) {
    for (int b = 0; b < nblocks; ++b) {
      double* J = jacobians[b];
      if (J == nullptr) continue;
      const int size = parameter_block_sizes()[b];
      double* out = J + row * size;
      if (b == next_block) {
        std::fill(out, out + size, 0.0);
        if (c < size) out[c] = next_factor;
        continue;
      }
      const double* src = S[c].data() + (b == lag_block ? lay.lag : offsets[b]);
      for (int j = 0; j < size; ++j) out[j] = factor * src[j];
    }
  };
  const model::RigLog& L = *f.log->log;
  int row = 0;
  auto measure_one = [&](int c, double measured, double scale) {
    const double a = (x[c] - measured) / scale;
    const double abs_a = std::abs(a);
    double r = a, dr = 1.0;
    if (abs_a > f.huber) {
      const double root = std::sqrt(2.0 * f.huber * abs_a - f.huber * f.huber);
      r = a > 0.0 ? root : -root;
      dr = f.huber / root;
    }
    residuals[row] = r;
    if (jac) write_row(row, c, dr / scale, 0.0);
    ++row;
  };
  auto measure = [&](int i) {
    measure_one(0, L.p_P_Pa[i], f.scale->p_Pa);
    measure_one(1, L.p_N_Pa[i], f.scale->p_Pa);
    if (!sliding) return;
    measure_one(3, L.y_m[i], f.scale->y_m);
    if (f.use_v) measure_one(2, L.v_m_s[i], f.scale->v_m_s);
  };

  // The lag in ms as a one-component jet: the spool's mean and its slope in the parameter.
  using LagJet = ceres::Jet<double, 1>;
  std::optional<SpoolInput<LagJet>> spool;
  if (f.raw_u != nullptr) spool.emplace(L.t_s, *f.raw_u, f.seg.first, LagJet(p[lag_block][0], 0) * 1e-3);
  for (int step = 0; step < f.seg.intervals; ++step) {
    const int i = f.seg.first + step;
    measure(i);
    const double h = L.t_s[i + 1] - L.t_s[i];
    const int sub = (*f.substeps)[i];
    const double hs = h / sub;
    double u = L.u_V[i], du_dlag = 0.0;
    if (spool) {
      const LagJet mean = spool->Next(i);
      u = mean.a, du_dlag = mean.v[0];
    }
    for (int q = 0; q < sub; ++q) {
      const double theta[4] = {double(q) / sub, (q + 0.5) / sub, (q + 0.5) / sub,
                               double(q + 1) / sub};
      const double c_stage[4] = {0.0, 0.5 * hs, 0.5 * hs, hs};
      const double w_stage[4] = {1.0, 2.0, 2.0, 1.0};
      double xs[4], k[4], kacc[4] = {0.0, 0.0, 0.0, 0.0};
      for (int st = 0; st < 4; ++st) {
        // Stage state x + c h k_prev (k holds the previous stage's rate).
        for (int c = 0; c < d; ++c) xs[c] = st == 0 ? x[c] : x[c] + c_stage[st] * k[c];
        if (jac && st > 0)
          for (int c = 0; c < d; ++c)
            for (int j = 0; j < W; ++j) Ss[c][j] = S[c][j] + c_stage[st] * K[c][j];
        const DrivenMotion mo =
            sliding ? DrivenMotion{} : DrivenMotionAt(*f.log, std::size_t(i), theta[st]);
        Rate(m, lay, sliding, u, du_dlag, xs, mo.v_m_s, mo.y_m, jac ? (st == 0 ? S : Ss) : nullptr, k,
             jac ? K : nullptr);
        for (int c = 0; c < d; ++c) kacc[c] += w_stage[st] * k[c];
        if (jac)
          for (int c = 0; c < d; ++c) {
            if (st == 0)
              for (int j = 0; j < W; ++j) acc[c][j] = K[c][j];
            else
              for (int j = 0; j < W; ++j) acc[c][j] += w_stage[st] * K[c][j];
          }
      }
      for (int c = 0; c < d; ++c) x[c] += (hs / 6.0) * kacc[c];
      if (jac)
        for (int c = 0; c < d; ++c)
          for (int j = 0; j < W; ++j) S[c][j] += (hs / 6.0) * acc[c][j];
    }
  }
  if (f.seg.measure_last) measure(f.seg.first + f.seg.intervals);
  if (f.next_size > 0) {
    const double* nx = p[next_block];
    const double w = f.continuity_weight;
    // p_P, p_N, v, y: the same order in both state blocks.
    const double scales[4] = {f.scale->p_Pa, f.scale->p_Pa, f.scale->v_m_s, f.scale->y_m};
    for (int c = 0; c < f.next_size; ++c) {
      residuals[row] = (x[c] - nx[c]) * (w / scales[c]);
      if (jac) write_row(row, c, w / scales[c], -w / scales[c]);
      ++row;
    }
  }
  return true;
}

}  // namespace pneumo::identify::detail
