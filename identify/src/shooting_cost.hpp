// Ceres residuals of the output-error fit (private). SegmentCost's autodiff is the reference of
// SegmentJacobianCost (segment_jacobian.hpp), which the fit uses; its double instance gives the
// plain residuals for the scale estimates.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include <ceres/jet.h>

#include "dataset.hpp"
#include "pneumo/model/actuator.hpp"
#include "scaling.hpp"
#include "segments.hpp"

namespace pneumo::identify::detail {

inline double ValueOf(double x) { return x; }
template <typename T, int N>
double ValueOf(const ceres::Jet<T, N>& x) { return x.a; }

// Huber applied to one residual: r unchanged for |r| <= delta, else sgn(r) sqrt(2 delta |r| -
// delta^2), so that the squared residual is Huber's rho. (Ceres' LossFunction acts on a whole
// residual block, which is a segment here; this keeps the loss per sample.)
template <typename T>
T Huber(const T& r, double delta) {
  using std::sqrt;
  const double a = std::abs(ValueOf(r));
  if (a <= delta) return r;
  const T root = sqrt(T(2.0 * delta) * (ValueOf(r) > 0.0 ? r : T(-r)) - T(delta * delta));
  return ValueOf(r) > 0.0 ? root : T(-root);
}

template <typename T>
T Hinge(const T& x) { return ValueOf(x) > 0.0 ? x : T(0.0); }

// The spool's mean position over each sample interval (dataset.hpp's SpoolLog) for a lag that
// is being fitted (T [s], a double or a Ceres jet), from the raw u, interval after interval.
// The spool starts at rest on u a warm-up of 16 times the largest lag before the first interval
// (its memory there, e^-16 at most, is 1.1e-7), or at the log's start: a start that does not
// move with T, so that the residuals are smooth in it. At T = 0 the mean is u and its slope in
// T is (u_prev - u) / h, the formula's limit.
template <typename T>
class SpoolInput {
 public:
  SpoolInput(const std::vector<double>& t_s, const std::vector<double>& u, int first, const T& lag_s)
      : t_(t_s), u_(u), lag_(lag_s), x_(0.0) {
    int start = first;
    while (start > 0 && t_s[first] - t_s[start] < 16.0 * kLargestValveLagS) --start;
    x_ = T(u[start]);
    for (int i = start; i < first; ++i) Next(i);
  }
  // The mean over interval i (the one after the last asked), the spool then at its end.
  T Next(int i) {
    using std::exp;
    const double h = t_[i + 1] - t_[i];
    const T ui(u_[i]);
    if (ValueOf(lag_) <= 0.0) {
      const T mean = ui + (x_ - ui) * (lag_ * (1.0 / h));
      x_ = ui;  // settled within the interval; its slope in T is 0 there
      return mean;
    }
    const T decay = exp(T(-h) / lag_);
    const T mean = ui + (x_ - ui) * (lag_ * (1.0 / h)) * (T(1.0) - decay);
    x_ = ui + (x_ - ui) * decay;
    return mean;
  }

 private:
  const std::vector<double>& t_;
  const std::vector<double>& u_;
  T lag_;
  T x_;
};

// Residual scales of one log's channels (updated between solves).
struct ChannelScales {
  double p_Pa{}, y_m{}, v_m_s{};
};

// Block order: 0 start state (4 sliding / 2 slow), 1 k, 2 flow P, 3 flow N, 4 dead volumes,
// then for sliding 5 mechanics (b, F_dry) and 6 mass; last the next segment's start state when
// there is continuity.
struct SegmentCost {
  const PreparedLog* log;
  const model::Model* m;
  const Scaling* s;
  const ChannelScales* scale;
  Segment seg;
  int next_size;  // 0, 2 or 4 components of continuity
  const std::vector<unsigned char>* substeps;  // RK4 steps per sample interval of the log
  double huber;
  double continuity_weight;
  double mass_prior_kg;
  bool use_v;
  // Non-null: the valves' lag is fitted, its block (in ms) last; u is this raw u through it.
  // Null: the log's u (already through a fixed lag, if any).
  const std::vector<double>* raw_u{nullptr};
  int lag_block() const { return (seg.sliding() ? 7 : 5) + (next_size > 0 ? 1 : 0); }

  int measured_samples() const { return seg.intervals + (seg.measure_last ? 1 : 0); }
  int residuals_per_sample() const { return seg.sliding() ? (use_v ? 4 : 3) : 2; }
  int num_residuals() const { return measured_samples() * residuals_per_sample() + next_size; }

  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const int n = s->degree + 1;
    std::array<T, kMaxCoefficients> coef[2][3];
    for (int c = 0; c < 2; ++c)
      for (int part = 0; part < 3; ++part)
        for (int mm = 0; mm < n; ++mm) {
          T sum(0.0);
          for (int j = mm; j < n; ++j)
            sum += T(s->bar_from_z[mm][j] * s->part_scale(part)) * p[2 + c][part * n + j];
          coef[c][part][mm] = sum;
        }
    const auto& g = m->geometry;
    model::ActuatorParams<T> a;
    a.area_P_m2 = T(g.area_P_m2), a.area_N_m2 = T(g.area_N_m2), a.stroke_m = T(g.stroke_m);
    a.dead_volume_P_m3 = p[4][0] * T(g.area_P_m2 * g.stroke_m);
    a.dead_volume_N_m3 = p[4][1] * T(g.area_N_m2 * g.stroke_m);
    a.polytropic_k = p[1][0];
    a.r_J_per_kg_K = T(m->gas.r_J_per_kg_K), a.temperature_K = T(m->gas.temperature_K);
    for (int c = 0; c < 2; ++c) {
      auto& f = c == 0 ? a.flow_P : a.flow_N;
      f.phi = std::span<const T>(coef[c][0].data(), n);
      f.psi_pos = std::span<const T>(coef[c][1].data(), n);
      f.psi_neg = std::span<const T>(coef[c][2].data(), n);
    }
    a.external_force_N = T(m->mechanics.external_force_N);
    const bool sliding = seg.sliding();
    T friction(0.0);
    a.mass_kg = T(1.0);
    a.viscous_N_s_per_m = T(0.0);
    if (sliding) {
      a.viscous_N_s_per_m = p[5][0] * T(s->force_scale_N / s->velocity_scale_m_s);
      friction = p[5][1] * T(s->force_scale_N * (seg.mode == IntervalMode::kForward ? 1.0 : -1.0));
      a.mass_kg = p[6][0] * T(mass_prior_kg);
    }
    const model::RigLog& L = *log->log;
    model::StateT<T> x;
    x.p_P_Pa = p[0][0], x.p_N_Pa = p[0][1];
    if (sliding) x.v_m_s = p[0][2], x.y_m = p[0][3];
    int k = 0;
    auto measure = [&](int i) {
      r[k++] = Huber((x.p_P_Pa - T(L.p_P_Pa[i])) * T(1.0 / scale->p_Pa), huber);
      r[k++] = Huber((x.p_N_Pa - T(L.p_N_Pa[i])) * T(1.0 / scale->p_Pa), huber);
      if (!sliding) return;
      r[k++] = Huber((x.y_m - T(L.y_m[i])) * T(1.0 / scale->y_m), huber);
      if (use_v) r[k++] = Huber((x.v_m_s - T(L.v_m_s[i])) * T(1.0 / scale->v_m_s), huber);
    };
    std::optional<SpoolInput<T>> spool;
    if (raw_u != nullptr) spool.emplace(L.t_s, *raw_u, seg.first, p[lag_block()][0] * T(1e-3));
    for (int step = 0; step < seg.intervals; ++step) {
      const int i = seg.first + step;
      measure(i);
      const double h = L.t_s[i + 1] - L.t_s[i];
      const int sub = (*substeps)[i];
      const double hs = h / sub;
      const T u = spool ? spool->Next(i) : T(L.u_V[i]);
      // Slow intervals: the pressure equations driven by the measured y and v.
      auto rate = [&](const model::StateT<T>& xs, double theta) {
        if (sliding) return model::Derivative(a, u, xs, friction);
        model::StateT<T> driven = xs;
        const DrivenMotion mo = DrivenMotionAt(*log, std::size_t(i), theta);
        driven.v_m_s = T(mo.v_m_s);
        driven.y_m = T(mo.y_m);
        model::StateT<T> d = model::Derivative(a, u, driven, T(0.0));
        d.v_m_s = T(0.0), d.y_m = T(0.0);
        return d;
      };
      x = Rk4AcrossInterval(x, sub, hs, rate);
    }
    if (seg.measure_last) measure(seg.first + seg.intervals);
    if (next_size > 0) {
      const T* nx = p[sliding ? 7 : 5];
      const double w = continuity_weight;
      r[k++] = (x.p_P_Pa - nx[0]) * T(w / scale->p_Pa);
      r[k++] = (x.p_N_Pa - nx[1]) * T(w / scale->p_Pa);
      if (next_size == 4) {
        r[k++] = (x.v_m_s - nx[2]) * T(w / scale->v_m_s);
        r[k++] = (x.y_m - nx[3]) * T(w / scale->y_m);
      }
    }
    return true;
  }
};

// Weak prior on one log's mass (parameter: M / prior).
struct MassPriorCost {
  double inverse_rel;
  template <typename T>
  bool operator()(const T* m, T* r) const {
    r[0] = (m[0] - T(1.0)) * T(inverse_rel);
    return true;
  }
};

// psi >= 0 and dq/dp <= tolerance (w = 0, +-u_scale) on a grid of z over the visited pressures:
// hinge penalties, zero (and flat) where the constraint holds.
struct FlowShapeCost {
  int degree;
  std::vector<double> z;
  double weight;
  double slope_tolerance;  // in q / q_scale per unit z
  int num_residuals() const { return static_cast<int>(z.size()) * 5; }
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const int n = degree + 1;
    int k = 0;
    for (double zi : z) {
      T val[3], slope[3];
      for (int part = 0; part < 3; ++part) {
        val[part] = T(0.0), slope[part] = T(0.0);
        double power = 1.0;
        for (int j = 0; j < n; ++j, power *= zi) {
          val[part] += p[0][part * n + j] * T(power);
          if (j + 1 < n) slope[part] += p[0][part * n + j + 1] * T((j + 1) * power);
        }
      }
      r[k++] = Hinge(T(-val[kPsiPos])) * T(weight);
      r[k++] = Hinge(T(-val[kPsiNeg])) * T(weight);
      r[k++] = Hinge(slope[kPhi] - T(slope_tolerance)) * T(weight);
      r[k++] = Hinge(slope[kPhi] + slope[kPsiPos] - T(slope_tolerance)) * T(weight);
      r[k++] = Hinge(slope[kPhi] - slope[kPsiNeg] - T(slope_tolerance)) * T(weight);
    }
    return true;
  }
};

// One valve benched, the other of the same type: the unbenched chamber's flow functions, in its
// own valve input w, near the benched one's. Per point and part (phi, psi+, psi-):
// (f_other - f_benched)(z) * inverse_sigma[part], sigma the difference expected at each
// pressure. p[0]: other, p[1]: benched.
struct SameValveCost {
  int degree;
  std::vector<double> z;
  double inverse_sigma[3];
  int num_residuals() const { return static_cast<int>(z.size()) * 3; }
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const int n = degree + 1;
    int k = 0;
    for (double zi : z)
      for (int part = 0; part < 3; ++part) {
        T d(0.0);
        double power = 1.0;
        for (int j = 0; j < n; ++j, power *= zi) d += (p[0][part * n + j] - p[1][part * n + j]) * T(power);
        r[k++] = d * T(inverse_sigma[part]);
      }
    return true;
  }
};

// Flow-bench points of one chamber: (q(w, p) - qm) / sigma with the Huber loss.
struct FlowBenchCost {
  const Scaling* s;
  std::vector<double> w_V, z, qm_normalized;
  double inverse_sigma;  // in q / q_scale units
  double huber;
  int num_residuals() const { return static_cast<int>(w_V.size()); }
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const int n = s->degree + 1;
    for (std::size_t i = 0; i < w_V.size(); ++i) {
      const int part = w_V[i] >= 0.0 ? kPsiPos : kPsiNeg;
      T phi(0.0), psi(0.0);
      double power = 1.0;
      for (int j = 0; j < n; ++j, power *= z[i]) {
        phi += p[0][kPhi * n + j] * T(power);
        psi += p[0][part * n + j] * T(power);
      }
      const T q = phi + psi * T(w_V[i] / s->u_scale_V);
      r[i] = Huber((q - T(qm_normalized[i])) * T(inverse_sigma), huber);
    }
    return true;
  }
};

}  // namespace pneumo::identify::detail
