#include "pneumo/synthesize/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bounds_detail.hpp"
#include "pneumo/model/actuator.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/law.hpp"

namespace pneumo::synthesize {

double Bound::relative_gap() const {
  const double scale = std::max(std::abs(upper), std::abs(lower));
  return scale > 0.0 ? (upper - lower) / scale : 0.0;
}

namespace detail {
namespace {

// [x (1 - r), x (1 + r)] rounded outwards.
std::array<double, 2> Relative(double x, double r) {
  return {NextDown(x * (1.0 - r)), NextUp(x * (1.0 + r))};
}

void CheckDomain(const model::Model& m, const Domain& domain) {
  PNEUMO_THROW_UNLESS(!domain.empty(), "synthesize: the domain has no box");
  const double half = 0.5 * m.geometry.stroke_m;
  for (const DomainBox& b : domain) {
    PNEUMO_THROW_UNLESS(b.y_m.lo >= -half && b.y_m.hi <= half,
                        "synthesize: domain positions must lie within the stroke");
    PNEUMO_THROW_UNLESS(b.p_P_Pa.lo > 0.0 && b.p_N_Pa.lo > 0.0,
                        "synthesize: domain pressures must be positive");
  }
}

int Sign(double x) { return x < 0.0 ? -1 : 1; }

}  // namespace

Constants<Interval> IntervalConstants(const model::Model& m, const model::UncertaintyBox& box,
                                      double fraction, const Domain& domain) {
  double lo = m.exhaust_pressure_Pa, hi = m.supply_pressure_Pa;
  for (const DomainBox& b : domain)
    lo = std::min({lo, b.p_P_Pa.lo, b.p_N_Pa.lo}), hi = std::max({hi, b.p_P_Pa.hi, b.p_N_Pa.hi});
  return MakeConstants<Interval>(m, box, fraction, lo, hi);
}

std::vector<PointBox> SearchBoxes(const model::Model& nominal, const model::UncertaintyBox& box,
                                  double fraction, const Domain& domain, double lambda) {
  CheckDomain(nominal, domain);
  PNEUMO_THROW_UNLESS(lambda >= 0.0, "synthesize: lambda must be >= 0");
  std::vector<PointBox> boxes;
  for (const DomainBox& d : domain) {
    PointBox b;
    b[kPP] = {d.p_P_Pa.lo, d.p_P_Pa.hi};
    b[kPN] = {d.p_N_Pa.lo, d.p_N_Pa.hi};
    b[kY] = {d.y_m.lo, d.y_m.hi};
    b[kV] = {d.v_m_s.lo, d.v_m_s.hi};
    b[kR] = {NextDown(d.dddy_ref_m_s3.lo + NextDown(lambda * d.ddy_ref_m_s2.lo)),
             NextUp(d.dddy_ref_m_s3.hi + NextUp(lambda * d.ddy_ref_m_s2.hi))};
    b[kMass] = Relative(nominal.mechanics.mass_kg, fraction * box.mass_rel);
    b[kVisc] = Relative(nominal.mechanics.viscous_N_s_per_m, fraction * box.viscous_rel);
    boxes.push_back(b);
  }
  return boxes;
}

Witness WitnessAt(const Domain& domain, const Vars<double>& x, double lambda) {
  Witness w;
  w.p_P_Pa = x[kPP];
  w.p_N_Pa = x[kPN];
  w.y_m = x[kY];
  w.v_m_s = x[kV];
  // The first domain box holding the point; r2, r3 at the same fraction t of their ranges.
  const DomainBox* home = &domain.front();
  for (const DomainBox& d : domain) {
    const double lo = d.dddy_ref_m_s3.lo + lambda * d.ddy_ref_m_s2.lo;
    const double hi = d.dddy_ref_m_s3.hi + lambda * d.ddy_ref_m_s2.hi;
    if (x[kPP] >= d.p_P_Pa.lo && x[kPP] <= d.p_P_Pa.hi && x[kPN] >= d.p_N_Pa.lo &&
        x[kPN] <= d.p_N_Pa.hi && x[kY] >= d.y_m.lo && x[kY] <= d.y_m.hi && x[kV] >= d.v_m_s.lo &&
        x[kV] <= d.v_m_s.hi && x[kR] >= lo - 1e-9 * (1 + std::abs(lo)) &&
        x[kR] <= hi + 1e-9 * (1 + std::abs(hi))) {
      home = &d;
      break;
    }
  }
  const double lo = home->dddy_ref_m_s3.lo + lambda * home->ddy_ref_m_s2.lo;
  const double hi = home->dddy_ref_m_s3.hi + lambda * home->ddy_ref_m_s2.hi;
  const double t = hi > lo ? std::clamp((x[kR] - lo) / (hi - lo), 0.0, 1.0) : 0.5;
  w.ddy_ref_m_s2 = home->ddy_ref_m_s2.lo + t * (home->ddy_ref_m_s2.hi - home->ddy_ref_m_s2.lo);
  w.dddy_ref_m_s3 = home->dddy_ref_m_s3.lo + t * (home->dddy_ref_m_s3.hi - home->dddy_ref_m_s3.lo);
  return w;
}

Evaluation Evaluate(const model::Model& nominal, const Witness& w, double lambda) {
  const model::Model truth = model::Perturbed(nominal, w.perturbation);
  const model::ActuatorParams<double> a = model::ParamsOf(truth);
  const model::State x{w.p_P_Pa, w.p_N_Pa, w.v_m_s, w.y_m};
  const auto c = model::CoefficientsOf(a, x, w.u_sign);
  const double* k = c.k;
  const double V_P = model::VolumeP(a, x.y_m), V_N = model::VolumeN(a, x.y_m);
  const double M = truth.mechanics.mass_kg;
  const double F = -(w.friction_N + truth.mechanics.external_force_N) / M;
  const double dF = -w.friction_rate_N_per_s / M;
  const double acc = k[7] * x.p_P_Pa + k[8] * x.p_N_Pa + k[9] * x.v_m_s + F;
  Evaluation e;
  e.A = k[7] / V_P * (k[1] + k[3] * x.p_P_Pa * x.v_m_s) +
        k[8] / V_N * (k[4] + k[6] * x.p_N_Pa * x.v_m_s) + k[9] * acc + dF - w.dddy_ref_m_s3 +
        lambda * (acc - w.ddy_ref_m_s2);
  e.B = k[7] * k[2] / V_P + k[8] * k[5] / V_N;
  const model::ReferencePoint ref{0.0, 0.0, w.ddy_ref_m_s2, w.dddy_ref_m_s3};
  const model::DriftAndGain d =
      model::NominalDriftAndGain(model::ParamsOf(nominal), x, ref, lambda, w.u_sign);
  e.A0 = d.A0;
  e.B0 = d.B0;
  e.B_bar = e.B / e.B0;
  e.A_bar = e.A - e.B_bar * e.A0;
  return e;
}

Bound MaxInverseGain(const model::Model& nominal, const Domain& domain,
                     const BoundsOptions& options) {
  const auto ci = IntervalConstants(nominal, {}, 0.0, domain);
  const auto cd = MakeConstants<double>(nominal, {}, 0.0);
  auto f = [](const auto& c, const auto& x) {
    using T = std::decay_t<decltype(x[0])>;
    const auto t = TermsAt(c, x, T(0.0));
    double worst = -std::numeric_limits<double>::infinity();
    for (int sign : {+1, -1}) {
      const T B0 = NominalGain(c, t, sign);
      if (!(Lower(B0) > 0.0)) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, Upper(T(1.0) / B0));
    }
    return worst;
  };
  MaximizeProblem problem{[&](const Vars<Interval>& x) { return f(ci, x); },
                          [&](const Vars<double>& x) { return f(cd, x); }};
  const auto boxes = SearchBoxes(nominal, {}, 0.0, domain, 0.0);
  const MaximizeResult start = GlobalMaximize(problem.value, boxes, options.global_evaluations / 4);
  const MaximizeResult r = Maximize(
      problem, boxes, {options.gap_tolerance, options.max_boxes, options.threads}, start);
  Bound b;
  b.upper = r.upper;
  b.lower = r.lower;
  b.converged = r.converged;
  b.boxes = r.boxes;
  b.witness = WitnessAt(domain, r.argmax, 0.0);
  b.witness.value = r.lower;
  return b;
}

}  // namespace detail

using namespace detail;

namespace {

Bound FromResult(const MaximizeResult& r, const Domain& domain, double lambda) {
  Bound b;
  b.upper = r.upper;
  b.lower = r.lower;
  b.converged = r.converged;
  b.boxes = r.boxes;
  b.witness = WitnessAt(domain, r.argmax, lambda);
  return b;
}

MaximizeResult Solve(const MaximizeProblem& problem, const std::vector<PointBox>& boxes,
                     const BoundsOptions& o) {
  const MaximizeResult start = GlobalMaximize(problem.value, boxes, o.global_evaluations);
  return Maximize(problem, boxes, {o.gap_tolerance, o.max_boxes, o.threads}, start);
}

// The psi factors and sign of u that reach E = s r_psi q at a point (see quantities.hpp).
void ChoosePsi(const Constants<double>& c, const StateTerms<double>& t, double s, Witness* w) {
  const double q_pos = QUpper(t.a_pos, t.c_pos), q_neg = QUpper(t.a_neg, t.c_neg);
  w->u_sign = q_pos >= q_neg ? +1 : -1;
  const double a = w->u_sign > 0 ? t.a_pos : t.a_neg;
  const double cc = w->u_sign > 0 ? t.c_pos : t.c_neg;
  w->perturbation.psi_P = 1.0 + s * c.r_psi * Sign(a);
  w->perturbation.psi_N = 1.0 + s * c.r_psi * Sign(cc);
}

}  // namespace

CertifiedBounds ComputeBounds(const model::Model& nominal, const model::UncertaintyBox& box,
                              double fraction, const Domain& domain, double lambda,
                              const BoundsOptions& options) {
  PNEUMO_THROW_UNLESS(fraction >= 0.0 && std::isfinite(fraction),
                      "synthesize: box_fraction must be >= 0");
  const auto ci = IntervalConstants(nominal, box, fraction, domain);
  const auto cd = MakeConstants<double>(nominal, box, fraction);
  const Interval lambda_i(lambda);
  const auto boxes = SearchBoxes(nominal, box, fraction, domain, lambda);
  CertifiedBounds out;
  out.lambda_per_s = lambda;

  {  // C: sup |A_bar|
    const MaximizeProblem problem{
        [&](const Vars<Interval>& x) { return SupAbsAbar(ci, x, lambda_i); },
        [&](const Vars<double>& x) { return SupAbsAbar(cd, x, lambda); }};
    const MaximizeResult r = Solve(problem, boxes, options);
    out.C = FromResult(r, domain, lambda);
    // The affine variables at their worst (signs as in quantities.hpp), then an independent eq. 14.
    const Vars<double>& x = r.argmax;
    const StateTerms<double> t = TermsAt(cd, x, lambda);
    const double M = x[kMass], b = x[kVisc], v = x[kV];
    const double mu = 1.0 / M;
    const double core = mu * (-(lambda * v * (b - cd.b0)) - t.Fd * (b / M - cd.b0 / cd.M0) +
                              v * (b * b / M - cd.b0 * cd.b0 / cd.M0)) +
                        (cd.M0 / M - 1.0) * x[kR];
    const double s = core >= 0.0 ? 1.0 : -1.0;
    Witness& w = out.C.witness;
    w.perturbation.mass = M / cd.M0;
    w.perturbation.viscous = b / cd.b0;
    w.perturbation.phi_P = 1.0 + s * cd.r_phi * Sign(t.gP);
    w.perturbation.phi_N = 1.0 - s * cd.r_phi * Sign(t.gN);
    w.perturbation.phi_P_offset_kg_per_s = s * cd.a_phi;
    w.perturbation.phi_N_offset_kg_per_s = -s * cd.a_phi;
    w.friction_N = -s * Sign(lambda - b * mu) * cd.friction_max;
    w.friction_rate_N_per_s = -s * cd.rate;
    ChoosePsi(cd, t, -s * Sign(t.A0), &w);
    w.value = std::abs(Evaluate(nominal, w, lambda).A_bar);
    out.C.lower = w.value;
  }
  for (int side : {+1, -1}) {  // K_M = max B_bar, K_m = min B_bar
    const MaximizeProblem problem{
        [&, side](const Vars<Interval>& x) {
          const auto r = BbarRange(ci, x);
          return side > 0 ? r[1] : -r[0];
        },
        [&, side](const Vars<double>& x) {
          const auto r = BbarRange(cd, x);
          return side > 0 ? r[1] : -r[0];
        }};
    const MaximizeResult r = Solve(problem, boxes, options);
    Bound b = FromResult(r, domain, lambda);
    b.witness.perturbation.mass = r.argmax[kMass] / cd.M0;
    ChoosePsi(cd, TermsAt(cd, r.argmax, lambda), double(side), &b.witness);
    b.witness.value = Evaluate(nominal, b.witness, lambda).B_bar;
    if (side > 0) {
      b.lower = b.witness.value;
      out.K_M = b;
    } else {  // certified side is the lower one
      b.lower = -r.upper;
      b.upper = b.witness.value;
      out.K_m = b;
    }
  }
  return out;
}

Bound ComputeUPeak(const model::Model& nominal, const Domain& domain, double lambda,
                   double alpha_M, const BoundsOptions& options) {
  const auto ci = IntervalConstants(nominal, {}, 0.0, domain);
  const auto cd = MakeConstants<double>(nominal, {}, 0.0);
  const Interval lambda_i(lambda), alpha_i(alpha_M);
  const MaximizeProblem problem{
      [&](const Vars<Interval>& x) { return UPeak(ci, x, lambda_i, alpha_i); },
      [&](const Vars<double>& x) { return UPeak(cd, x, lambda, alpha_M); }};
  const auto boxes = SearchBoxes(nominal, {}, 0.0, domain, lambda);
  const MaximizeResult r = Solve(problem, boxes, options);
  Bound b = FromResult(r, domain, lambda);
  // The sign of u that asks most, evaluated independently.
  double best = -1.0;
  int best_sign = 1;
  for (int sign : {+1, -1}) {
    b.witness.u_sign = sign;
    const Evaluation e = Evaluate(nominal, b.witness, lambda);
    const double u = std::max(0.0, alpha_M - sign * e.A0) / e.B0;
    if (u > best) best = u, best_sign = sign;
  }
  b.witness.u_sign = best_sign;
  b.witness.value = best;
  b.lower = best;
  return b;
}

nlohmann::json ToJson(const Witness& w, const model::Model& nominal) {
  const model::Mechanics& m = nominal.mechanics;
  return {{"p_P_Pa", w.p_P_Pa},
          {"p_N_Pa", w.p_N_Pa},
          {"y_m", w.y_m},
          {"v_m_s", w.v_m_s},
          {"ddy_ref_m_s2", w.ddy_ref_m_s2},
          {"dddy_ref_m_s3", w.dddy_ref_m_s3},
          {"u_sign", w.u_sign},
          {"mass_kg", m.mass_kg * w.perturbation.mass},
          {"viscous_N_s_per_m", m.viscous_N_s_per_m * w.perturbation.viscous},
          {"phi_P_factor", w.perturbation.phi_P},
          {"phi_N_factor", w.perturbation.phi_N},
          {"phi_P_offset_kg_per_s", w.perturbation.phi_P_offset_kg_per_s},
          {"phi_N_offset_kg_per_s", w.perturbation.phi_N_offset_kg_per_s},
          {"psi_P_factor", w.perturbation.psi_P},
          {"psi_N_factor", w.perturbation.psi_N},
          {"dry_friction_N", w.friction_N},
          {"dry_friction_rate_N_per_s", w.friction_rate_N_per_s},
          {"value", w.value}};
}

}  // namespace pneumo::synthesize
