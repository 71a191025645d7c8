#include "output_error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "output_error_impl.hpp"
#include "segment_jacobian.hpp"
#include "signals.hpp"
#include "simulate.hpp"

namespace pneumo::identify::detail {
namespace {

// Jet width of the flow-shape and bench costs: one chamber's 3 (degree + 1) coefficients.
constexpr int kFlowStride = 3 * kMaxCoefficients;
constexpr int kSegmentStride = 16;  // jet width per pass of the autodiff reference
constexpr double kContinuityWeight = 10;  // continuity residual per channel scale
constexpr double kShapeWeight = 1.0e4;    // flow-shape penalty per unit of q / q_scale
// A polynomial cannot follow the flat choked part of the characteristic exactly: slopes of q up
// to 5 % of q_scale per unit z (half the pressure range) are tolerated.
constexpr double kSlopeTolerance = 0.05;

}  // namespace

std::vector<double*> OutputErrorFit::Impl::SharedBlocks() {
  std::vector<double*> b{&params.k, params.flow[0].data(), params.flow[1].data()};
  if ((options.dead_volumes == DeadVolumes::kFree)) b.push_back(params.dead_volume);
  if (FitsValveLag(options)) b.push_back(&params.valve_lag_ms);
  b.push_back(params.mechanics);
  for (double& m : params.mass) b.push_back(&m);
  return b;
}

std::vector<int> OutputErrorFit::Impl::SharedSizes() const {
  const int f = 3 * (scaling.degree + 1);
  std::vector<int> s{1, f, f};
  if ((options.dead_volumes == DeadVolumes::kFree)) s.push_back(2);
  if (FitsValveLag(options)) s.push_back(1);
  s.push_back(2);
  for (std::size_t l = 0; l < params.mass.size(); ++l) s.push_back(1);
  return s;
}

namespace {

// With one valve benched and valve_prior_rel > 0, the other chamber's flows are tied to the
// benched one's (SameValveCost) over the bench's pressures, sigma = valve_prior_rel times each
// part's peak |f| there at the start (the start fitted the bench).
void AddSameValvePrior(const std::vector<BenchData>& bench, double valve_prior_rel, const Scaling& s,
                       Parameters* P, ceres::Problem* problem) {
  bool benched[2] = {false, false};
  double lo = 1e300, hi = -1e300;
  for (const auto& b : bench) benched[b.chamber] = true;
  if (valve_prior_rel <= 0.0 || benched[0] == benched[1]) return;
  const int known = benched[0] ? 0 : 1, other = 1 - known;
  for (const auto& b : bench)
    for (double p : b.p_Pa) lo = std::min(lo, p), hi = std::max(hi, p);
  auto* prior = new SameValveCost{s.degree, {}, {}};
  for (int i = 0; i <= 20; ++i) prior->z.push_back(s.z(lo + (hi - lo) * i / 20.0));
  const int n = s.degree + 1;
  for (int part = 0; part < 3; ++part) {
    double peak = 0.0;
    for (double zi : prior->z) {
      double v = 0.0, power = 1.0;
      for (int j = 0; j < n; ++j, power *= zi) v += P->flow[known][part * n + j] * power;
      peak = std::max(peak, std::abs(v));
    }
    prior->inverse_sigma[part] = peak > 0.0 ? 1.0 / (valve_prior_rel * peak) : 0.0;
  }
  auto* cost = new ceres::DynamicAutoDiffCostFunction<SameValveCost, kFlowStride>(prior);
  cost->AddParameterBlock(int(P->flow[other].size()));
  cost->AddParameterBlock(int(P->flow[known].size()));
  cost->SetNumResiduals(prior->num_residuals());
  problem->AddResidualBlock(cost, nullptr, P->flow[other].data(), P->flow[known].data());
}

}  // namespace

OutputErrorFit::OutputErrorFit(const std::vector<PreparedLog>& logs,
                               const std::vector<BenchData>& bench, const model::Model& initial,
                               const Scaling& scaling, const Parameters& start,
                               const IdentifyOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.logs = &logs;
  im.initial = initial;
  im.scaling = scaling;
  im.options = options;
  im.params = start;
  im.segments = MakeSegments(logs, options.segment_length_s);
  for (const auto& log : logs) {
    im.noise.push_back({log.sigma_p_Pa, log.sigma_y_m, log.sigma_v_m_s});
  }
  im.scales = im.noise;
  {
    std::vector<double> priors;
    for (const auto& log : logs) priors.push_back(log.mass_prior_kg);
    model::Model start_model = ModelOf(initial, scaling, start, priors);
    for (const auto& log : logs) {
      start_model.mechanics.mass_kg = log.mass_prior_kg;
      im.substeps.push_back(Substeps(log, start_model, options.integration_step_s));
    }
  }
  const Scaling* s = &im.scaling;
  ceres::Problem& problem = im.problem;
  Parameters& P = im.params;

  problem.AddParameterBlock(&P.k, 1);
  problem.SetParameterLowerBound(&P.k, 0, 1.0);
  problem.SetParameterUpperBound(&P.k, 0, 1.4);
  for (int c = 0; c < 2; ++c) problem.AddParameterBlock(P.flow[c].data(), int(P.flow[c].size()));
  problem.AddParameterBlock(P.dead_volume, 2);
  for (int c = 0; c < 2; ++c) {
    problem.SetParameterLowerBound(P.dead_volume, c, 1e-3);
    problem.SetParameterUpperBound(P.dead_volume, c, 10.0);
  }
  if (!(options.dead_volumes == DeadVolumes::kFree)) problem.SetParameterBlockConstant(P.dead_volume);
  problem.AddParameterBlock(P.mechanics, 2);
  for (int c = 0; c < 2; ++c) {
    problem.SetParameterLowerBound(P.mechanics, c, 0.0);
    problem.SetParameterUpperBound(P.mechanics, c, 10.0);
  }
  for (std::size_t l = 0; l < logs.size(); ++l) {
    problem.AddParameterBlock(&P.mass[l], 1);
    problem.SetParameterLowerBound(&P.mass[l], 0, 0.02);
    problem.SetParameterUpperBound(&P.mass[l], 0, 50.0);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MassPriorCost, 1, 1>(
                                 new MassPriorCost{1.0 / options.mass_prior_rel}),
                             nullptr, &P.mass[l]);
  }

  const bool fit_lag = FitsValveLag(options);
  if (fit_lag) {
    problem.AddParameterBlock(&P.valve_lag_ms, 1);
    problem.SetParameterLowerBound(&P.valve_lag_ms, 0, 0.0);
    problem.SetParameterUpperBound(&P.valve_lag_ms, 0, kLargestValveLagMs);
  }

  // Start states from the (smoothed) measurements.
  im.states.resize(im.segments.size());
  for (std::size_t j = 0; j < im.segments.size(); ++j) {
    const Segment& seg = im.segments[j];
    const PreparedLog& log = logs[seg.log];
    const std::size_t i = static_cast<std::size_t>(seg.first);
    auto& x = im.states[j];
    x = {log.log->p_P_Pa[i], log.log->p_N_Pa[i]};
    if (seg.sliding()) {
      x.push_back(log.v[i]);
      x.push_back(log.log->y_m[i]);
    }
    problem.AddParameterBlock(x.data(), int(x.size()));
    for (int c = 0; c < 2; ++c) problem.SetParameterLowerBound(x.data(), c, 1e-3 * initial.supply_pressure_Pa);
  }
  for (std::size_t j = 0; j < im.segments.size(); ++j) {
    const Segment& seg = im.segments[j];
    const PreparedLog& log = logs[seg.log];
    const int next_size = seg.next < 0 ? 0
                          : (seg.sliding() && im.segments[seg.next].sliding()) ? 4 : 2;
    auto* functor = new SegmentCost{&log, &im.initial, s, &im.scales[seg.log], seg, next_size,
                                    &im.substeps[seg.log], options.huber_threshold,
                                    kContinuityWeight, log.mass_prior_kg,
                                    log.measured_velocity_used};
    if (fit_lag) functor->raw_u = &log.raw_u;
    im.segment_costs.push_back(functor);
    std::vector<double*> blocks{im.states[j].data(), &P.k, P.flow[0].data(), P.flow[1].data(),
                                P.dead_volume};
    std::vector<int> sizes{seg.state_size(), 1, int(P.flow[0].size()), int(P.flow[1].size()), 2};
    if (seg.sliding()) {
      sizes.push_back(2);
      sizes.push_back(1);
      blocks.push_back(P.mechanics);
      blocks.push_back(&P.mass[seg.log]);
    }
    if (next_size > 0) {
      sizes.push_back(im.segments[seg.next].state_size());
      blocks.push_back(im.states[seg.next].data());
    }
    if (fit_lag) {
      sizes.push_back(1);
      blocks.push_back(&P.valve_lag_ms);
    }
    // Analytic sensitivities: autodiff of the RK4 steps costs about ten times as much; it stays
    // available (`autodiff_segments`) as the reference. Either cost owns the functor.
    ceres::CostFunction* cost = nullptr;
    if (options.autodiff_segments) {
      auto* autodiff = new ceres::DynamicAutoDiffCostFunction<SegmentCost, kSegmentStride>(functor);
      for (int size : sizes) autodiff->AddParameterBlock(size);
      autodiff->SetNumResiduals(functor->num_residuals());
      cost = autodiff;
    } else {
      cost = new SegmentJacobianCost(functor, sizes);
    }
    problem.AddResidualBlock(cost, nullptr, blocks);
  }

  // Flow shape over the pressures the logs visit, per chamber.
  for (int c = 0; c < 2; ++c) {
    double lo = 1e300, hi = -1e300;
    for (const auto& log : logs) {
      lo = std::min(lo, c == 0 ? log.p_P_min : log.p_N_min);
      hi = std::max(hi, c == 0 ? log.p_P_max : log.p_N_max);
    }
    for (const auto& b : bench)
      if (b.chamber == c)
        for (double p : b.p_Pa) lo = std::min(lo, p), hi = std::max(hi, p);
    auto* shape = new FlowShapeCost{s->degree, {}, kShapeWeight, kSlopeTolerance};
    for (int i = 0; i <= 20; ++i) shape->z.push_back(s->z(lo + (hi - lo) * i / 20.0));
    auto* cost = new ceres::DynamicAutoDiffCostFunction<FlowShapeCost, kFlowStride>(shape);
    cost->AddParameterBlock(int(P.flow[c].size()));
    cost->SetNumResiduals(shape->num_residuals());
    problem.AddResidualBlock(cost, nullptr, P.flow[c].data());
  }
  for (const auto& b : bench) {
    auto* f = new FlowBenchCost{s, b.w_V, {}, {}, s->q_scale_kg_per_s / b.sigma_kg_per_s,
                                options.huber_threshold};
    for (std::size_t i = 0; i < b.w_V.size(); ++i) {
      f->z.push_back(s->z(b.p_Pa[i]));
      f->qm_normalized.push_back(b.qm_kg_per_s[i] / s->q_scale_kg_per_s);
    }
    auto* cost = new ceres::DynamicAutoDiffCostFunction<FlowBenchCost, kFlowStride>(f);
    cost->AddParameterBlock(int(P.flow[b.chamber].size()));
    cost->SetNumResiduals(f->num_residuals());
    problem.AddResidualBlock(cost, nullptr, P.flow[b.chamber].data());
  }
  AddSameValvePrior(bench, options.valve_prior_rel, *s, &P, &problem);
}

OutputErrorFit::~OutputErrorFit() = default;

const Parameters& OutputErrorFit::parameters() const { return impl_->params; }
std::size_t OutputErrorFit::segment_count() const { return impl_->segments.size(); }

namespace {

// Robust scales (1.4826 median |e|) of each log's raw residuals (no Huber) per channel.
std::vector<ChannelScales> ResidualScales(OutputErrorFit::Impl& im) {
  const std::size_t L = im.logs->size();
  std::vector<std::vector<double>> raw_p(L), raw_y(L), raw_v(L);
  std::vector<double> res;
  for (std::size_t j = 0; j < im.segments.size(); ++j) {
    SegmentCost plain = *im.segment_costs[j];
    plain.huber = 1e300;
    const ChannelScales& sc = im.scales[plain.seg.log];
    std::vector<const double*> blocks{im.states[j].data(), &im.params.k, im.params.flow[0].data(),
                                      im.params.flow[1].data(), im.params.dead_volume};
    if (plain.seg.sliding()) {
      blocks.push_back(im.params.mechanics);
      blocks.push_back(&im.params.mass[plain.seg.log]);
    }
    if (plain.next_size > 0) blocks.push_back(im.states[plain.seg.next].data());
    if (plain.raw_u != nullptr) blocks.push_back(&im.params.valve_lag_ms);
    res.assign(plain.num_residuals(), 0.0);
    plain(blocks.data(), res.data());
    const int per = plain.residuals_per_sample();
    for (int q = 0; q < plain.measured_samples(); ++q) {
      raw_p[plain.seg.log].push_back(res[q * per] * sc.p_Pa);
      raw_p[plain.seg.log].push_back(res[q * per + 1] * sc.p_Pa);
      if (per >= 3) raw_y[plain.seg.log].push_back(res[q * per + 2] * sc.y_m);
      if (per >= 4) raw_v[plain.seg.log].push_back(res[q * per + 3] * sc.v_m_s);
    }
  }
  std::vector<ChannelScales> out(L);
  for (std::size_t l = 0; l < L; ++l) {
    out[l].p_Pa = std::max(im.noise[l].p_Pa, RobustScale(raw_p[l]));
    out[l].y_m = std::max(im.noise[l].y_m, RobustScale(raw_y[l]));
    out[l].v_m_s = std::max(im.noise[l].v_m_s, RobustScale(raw_v[l]));
  }
  return out;
}

}  // namespace

SolveReport OutputErrorFit::Solve() {
  Impl& im = *impl_;
  const auto start = std::chrono::steady_clock::now();
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = im.options.max_iterations;
  so.num_threads = std::max(1, im.options.num_threads);
  // A relative cost change of 1e-7 is far below what the parameters' standard deviations resolve;
  // tighter tolerances only add slow (linear-rate) iterations at the end of each pass.
  so.function_tolerance = im.options.function_tolerance;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-10;
  // With bounds, Ceres follows each trust-region step by a projected Armijo line search; with
  // bisection it needs only costs, where interpolation would evaluate a Jacobian at each trial
  // point (on the benchmark log: 63 -> 39 iterations, 1.0 instead of 2.4 Jacobians each).
  so.line_search_interpolation_type = ceres::BISECTION;
  so.logging_type = ceres::SILENT;
  if (std::getenv("PNEUMO_IDENTIFY_VERBOSE") != nullptr) {
    so.logging_type = ceres::PER_MINIMIZER_ITERATION;
    so.minimizer_progress_to_stdout = true;
  }
  SolveReport report;
  // Residual scales start at the start model's residual level (so that the Huber loss begins in
  // its quadratic zone, where Gauss-Newton models it well), then follow the residuals of each
  // solution; a pass is repeated while a scale moves by more than a factor 1.5.
  // Element-wise: the residuals hold pointers into im.scales.
  auto set_scales = [&im](const std::vector<ChannelScales>& next) {
    std::copy(next.begin(), next.end(), im.scales.begin());
  };
  set_scales(ResidualScales(im));
  if (so.minimizer_progress_to_stdout)
    for (const auto& sc : im.scales)
      std::fprintf(stderr, "scales: p %.4g Pa, y %.4g m, v %.4g m/s\n", sc.p_Pa, sc.y_m, sc.v_m_s);
  for (int pass = 0; pass < 4; ++pass) {
    ceres::Solver::Summary summary;
    ceres::Solve(so, &im.problem, &summary);
    report.iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (pass == 0) report.initial_cost = summary.initial_cost;
    report.final_cost = summary.final_cost;
    report.converged = summary.termination_type == ceres::CONVERGENCE;
    report.message = summary.message;
    report.residuals = static_cast<std::size_t>(summary.num_residuals);
    report.parameters = static_cast<std::size_t>(summary.num_effective_parameters);
    if (!summary.IsSolutionUsable()) break;
    const std::vector<ChannelScales> next = ResidualScales(im);
    bool changed = false;
    auto moved = [](double a, double b) { return a > 1.5 * b || b > 1.5 * a; };
    for (std::size_t l = 0; l < next.size(); ++l)
      changed |= moved(next[l].p_Pa, im.scales[l].p_Pa) || moved(next[l].y_m, im.scales[l].y_m) ||
                 moved(next[l].v_m_s, im.scales[l].v_m_s);
    if (!changed) break;
    set_scales(next);
  }
  report.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace pneumo::identify::detail
