// Identify(): equation error, output error, statistics, fit figures, box, the fit block.
#include "pneumo/identify/identify.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "coverage.hpp"
#include "dataset.hpp"
#include "equation_error.hpp"
#include "output_error.hpp"
#include "pneumo/identify/report.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "signals.hpp"
#include "simulate.hpp"
#include "friction_rate.hpp"
#include "uncertainty.hpp"

namespace pneumo::identify {
namespace {

using detail::PreparedLog;

std::vector<double> priors_of(const std::vector<PreparedLog>& logs) {
  std::vector<double> out;
  for (const auto& l : logs) out.push_back(l.mass_prior_kg);
  return out;
}

// The bench's own scatter: along each input level, sorted by pressure, every inner point against
// the chord of its neighbours; the residual is noise plus curvature, and the median (MAD) keeps
// the few points where the characteristic bends hard (near supply) from counting as noise.
// Fewer than 8 such points: `fallback`.
double BenchNoiseSigma(const model::FlowMeasurements& flow, double fallback) {
  std::vector<std::size_t> order(flow.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return flow.u_V[a] != flow.u_V[b] ? flow.u_V[a] < flow.u_V[b] : flow.p_Pa[a] < flow.p_Pa[b];
  });
  std::vector<double> scaled;
  for (std::size_t k = 1; k + 1 < order.size(); ++k) {
    const std::size_t a = order[k - 1], i = order[k], b = order[k + 1];
    if (flow.u_V[a] != flow.u_V[i] || flow.u_V[b] != flow.u_V[i]) continue;
    const double span = flow.p_Pa[b] - flow.p_Pa[a];
    if (!(span > 0.0)) continue;
    const double wa = (flow.p_Pa[b] - flow.p_Pa[i]) / span, wb = 1.0 - wa;
    const double r = flow.qm_kg_per_s[i] - wa * flow.qm_kg_per_s[a] - wb * flow.qm_kg_per_s[b];
    scaled.push_back(std::abs(r) / std::sqrt(1.0 + wa * wa + wb * wb));  // white noise: sigma
  }
  if (scaled.size() < 8) return fallback;
  std::nth_element(scaled.begin(), scaled.begin() + static_cast<std::ptrdiff_t>(scaled.size() / 2),
                   scaled.end());
  return 1.4826 * scaled[scaled.size() / 2];
}

std::vector<detail::BenchData> BenchOf(const std::vector<NamedFlow>& flows,
                                       const model::Model& initial, const IdentifyOptions& options,
                                       std::string* problem) {
  std::vector<detail::BenchData> out;
  for (const auto& f : flows) {
    if (f.flow.size() == 0) {
      *problem = "flow file '" + f.name + "': no measurements";
      return {};
    }
    if (f.flow.supply_pressure_Pa &&
        std::abs(*f.flow.supply_pressure_Pa / initial.supply_pressure_Pa - 1.0) > 0.02) {
      std::ostringstream s;
      s << "flow file '" << f.name << "': supply_pressure_Pa " << *f.flow.supply_pressure_Pa
        << " differs from the initial model's " << initial.supply_pressure_Pa;
      *problem = s.str();
      return {};
    }
    double qmax = 0.0;
    for (double q : f.flow.qm_kg_per_s) qmax = std::max(qmax, std::abs(q));
    const double sigma = options.flow_bench_rel_sigma > 0.0
                             ? options.flow_bench_rel_sigma * qmax
                             : BenchNoiseSigma(f.flow, 0.01 * qmax);
    for (int c = 0; c < 2; ++c) {
      if (f.chamber == FlowChamber::kP && c == 1) continue;
      if (f.chamber == FlowChamber::kN && c == 0) continue;
      detail::BenchData b;
      b.chamber = c;
      b.w_V = f.flow.u_V, b.p_Pa = f.flow.p_Pa, b.qm_kg_per_s = f.flow.qm_kg_per_s;
      b.sigma_kg_per_s = std::max(sigma, 1e-12);
      out.push_back(std::move(b));
    }
  }
  return out;
}

std::string InitialProblem(const model::Model& m) {
  const auto& g = m.geometry;
  if (!(g.area_P_m2 > 0.0 && g.area_N_m2 > 0.0 && g.stroke_m > 0.0))
    return "initial model: areas and stroke must be positive";
  if (!(g.dead_volume_P_m3 > 0.0 && g.dead_volume_N_m3 > 0.0))
    return "initial model: dead volumes must be positive";
  if (!(m.supply_pressure_Pa > m.exhaust_pressure_Pa && m.exhaust_pressure_Pa > 0.0))
    return "initial model: supply pressure must exceed a positive exhaust pressure";
  if (!(m.gas.r_J_per_kg_K > 0.0 && m.gas.temperature_K > 0.0))
    return "initial model: r and T must be positive";
  return {};
}

}  // namespace

const char* ToString(IdentifyStatus status) {
  switch (status) {
    case IdentifyStatus::kConverged: return "converged";
    case IdentifyStatus::kNotConverged: return "not_converged";
    case IdentifyStatus::kRankDeficient: return "rank_deficient";
    case IdentifyStatus::kInsufficientExcitation: return "insufficient_excitation";
    case IdentifyStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

FlowChamber ChamberOfFlow(const model::FlowMeasurements& flow, const std::string& name) {
  for (const auto& [key, value] : flow.metadata) {
    if (key != "valve" && key != "chamber") continue;
    if (value == "P") return FlowChamber::kP;
    if (value == "N") return FlowChamber::kN;
    throw std::invalid_argument(name + ": metadata '" + key + ": " + value +
                                "': expected P or N");
  }
  return FlowChamber::kBoth;
}

LogFit EvaluateFit(const model::Model& m, const NamedLog& log, std::optional<double> mass_kg,
                   const IdentifyOptions& options) {
  const PreparedLog p = detail::Prepare(log, m, options);
  LogFit fit;
  fit.name = log.name;
  fit.samples = p.n;
  fit.mass_prior_kg = p.mass_prior_kg;
  fit.mass_std_kg = std::nan("");
  if (p.n < 50) {
    fit.p_P_fit_percent = fit.p_N_fit_percent = fit.position_fit_percent = std::nan("");
    return fit;
  }
  fit.mass_kg = mass_kg ? *mass_kg : detail::EquationErrorMass(p, m);
  if (!(fit.mass_kg > 0.0)) fit.mass_kg = p.mass_prior_kg;
  std::vector<double> pP, pN;
  detail::SimulateDrivenPressures(m, p, options.integration_step_s, &pP, &pN);
  fit.p_P_fit_percent = detail::FitPercent(log.log.p_P_Pa, pP);
  fit.p_N_fit_percent = detail::FitPercent(log.log.p_N_Pa, pN);
  fit.position_fit_percent = detail::PositionPredictionFit(
      m, fit.mass_kg, p, options.prediction_horizon_s, options.integration_step_s);
  return fit;
}

PressureTrace SimulatePressures(const model::Model& m, const model::RigLog& log,
                                const IdentifyOptions& options) {
  const NamedLog named{"log", log, ""};
  const PreparedLog p = detail::Prepare(named, m, options);
  PressureTrace trace;
  trace.t_s = log.t_s, trace.p_P_Pa = log.p_P_Pa, trace.p_N_Pa = log.p_N_Pa;
  if (p.n < 2) return trace;
  detail::SimulateDrivenPressures(m, p, options.integration_step_s, &trace.p_P_model_Pa,
                                  &trace.p_N_model_Pa);
  return trace;
}

namespace {

// What the data cannot tell, after DeriveBox (the box's derivation stays apart): the identified
// model's nominal closed loop on the operating trajectory against the logs and the bench, and
// the box widened where they do not cover it. Without a usable closed loop: not assessed.
void ApplyCoverage(IdentifyResult* r, const std::vector<PreparedLog>& prepared,
                   const std::vector<detail::BenchData>& bench, const model::Model& initial,
                   const CoverageOptions& o, bool phi_absolute) {
  if (!o.enabled) return;
  const model::Trajectory t =
      o.trajectory ? *o.trajectory : model::PaperTrajectory(initial.geometry.stroke_m);
  const std::string name = !o.trajectory_name.empty() ? o.trajectory_name
                           : o.trajectory             ? std::string("the given trajectory")
                                                      : std::string("the paper's trajectory");
  char text[320];
  std::snprintf(text, sizeof text,
                "the identified model in closed loop (exact sensors) tracking %s (%.3g s) with "
                "the twisting law alpha_m %.3g, alpha_M %.3g, lambda %.3g, u_max %.3g V",
                name.c_str(), t.duration_s(), o.controller.alpha_m, o.controller.alpha_M,
                o.controller.lambda_per_s, o.controller.u_max_V);
  try {
    const auto operating = detail::OperatingPoints(r->model, t, o.controller);
    r->coverage = detail::AssessCoverage(r->model, operating, prepared, bench, o, text);
  } catch (const std::exception& e) {
    r->coverage = {};
    r->coverage.operating = std::string("not assessed: ") + e.what();
    return;
  }
  r->box = detail::WidenForCoverage(r->box, r->model, phi_absolute, &r->coverage, o);
}

// The poorly identifiable directions of `st`, each by its largest components (|c| >= 0.2).
std::vector<WeakDirection> WeakDirectionsOf(const detail::Statistics& st,
                                            const std::vector<std::string>& names) {
  std::vector<WeakDirection> out;
  for (const auto& [lambda, dir] : st.weak) {
    WeakDirection w;
    w.relative_eigenvalue = lambda;
    std::vector<std::pair<std::string, double>> comp;
    for (Eigen::Index i = 0; i < dir.size(); ++i)
      if (std::abs(dir(i)) >= 0.2) comp.emplace_back(names[std::size_t(i)], dir(i));
    std::sort(comp.begin(), comp.end(),
              [](const auto& a, const auto& b) { return std::abs(a.second) > std::abs(b.second); });
    if (comp.size() > 6) comp.resize(6);
    w.components = std::move(comp);
    out.push_back(std::move(w));
  }
  return out;
}

// Rank deficient only in flow coefficients of degree 2 and above: the degree the equation error
// chose is more than the logs determine (one valve benched, PRBS logs: the unbenched chamber's
// z2-z4 at degree 5), not a missing excitation (which leaves z0, z1 or the mechanics weak too).
bool WeakOnlyInHighFlowCoefficients(const std::vector<WeakDirection>& weak) {
  if (weak.empty()) return false;
  for (const WeakDirection& w : weak) {
    if (w.components.empty()) return false;  // no component of 0.2 or more: nothing to name
    for (const auto& [name, component] : w.components) {
      const auto z = name.rfind("_z");
      const bool flow = name.rfind("phi_", 0) == 0 || name.rfind("psi_", 0) == 0;
      if (!flow || z == std::string::npos || std::atoi(name.c_str() + z + 2) < 2) return false;
    }
  }
  return true;
}
bool WeakOnlyInHighFlowCoefficients(const IdentifyResult& r) {
  return r.status == IdentifyStatus::kRankDeficient && WeakOnlyInHighFlowCoefficients(r.weak_directions);
}

// A fitted lag starts at the one given, else at a servovalve's typical 2 ms.
double FittedLagStart(const IdentifyOptions& o) { return o.valve_lag_s > 0.0 ? o.valve_lag_s : 2e-3; }

// One identification with the dead volumes free or fixed (options.dead_volumes is not kAuto).
IdentifyResult IdentifyOnce(const std::vector<NamedLog>& logs, const model::Model& initial,
                            const std::vector<NamedFlow>& flows, const IdentifyOptions& asked,
                            const std::vector<NamedLog>& validation_logs) {
  const bool free_volumes = asked.dead_volumes == DeadVolumes::kFree;
  const bool fit_lag = detail::FitsValveLag(asked);
  // A fitted lag starts at FittedLagStart; the equation error runs on u through it.
  IdentifyOptions options = asked;
  if (fit_lag) options.valve_lag_s = FittedLagStart(asked);
  PNEUMO_THROW_UNLESS(!fit_lag || options.valve_lag_s <= detail::kLargestValveLagS,
                      "IdentifyOptions: a fitted valve lag starts within [0, 20] ms");
  PNEUMO_THROW_UNLESS(options.flow_degree >= 0 && options.flow_degree <= 5,
                      "IdentifyOptions: flow_degree in 0..5");
  PNEUMO_THROW_UNLESS(options.max_flow_degree >= 1 && options.max_flow_degree <= 5,
                      "IdentifyOptions: max_flow_degree in 1..5");
  PNEUMO_THROW_UNLESS(options.valve_lag_s >= 0.0 && options.valve_lag_s <= 0.1,
                      "IdentifyOptions: valve_lag_s in [0, 0.1] s");
  PNEUMO_THROW_UNLESS(options.segment_length_s > 0.0 && options.integration_step_s > 0.0 &&
                          options.prediction_horizon_s > 0.0 && options.mass_prior_rel > 0.0 &&
                          options.huber_threshold > 0.0 &&
                          options.function_tolerance > 0.0,
                      "IdentifyOptions: lengths, steps and scales must be positive");
  IdentifyResult result;
  result.model = initial;
  auto fail = [&](IdentifyStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.model.fit = {{"status", ToString(status)}, {"message", result.message}};
    return result;
  };
  if (logs.empty()) return fail(IdentifyStatus::kInvalidInput, "no logs to identify from");
  if (const std::string problem = InitialProblem(initial); !problem.empty())
    return fail(IdentifyStatus::kInvalidInput, problem);

  std::string bench_problem;
  const auto bench = BenchOf(flows, initial, options, &bench_problem);
  if (!bench_problem.empty()) return fail(IdentifyStatus::kInvalidInput, bench_problem);
  double u_max = 0.0;
  for (const auto& log : logs)
    for (double u : log.log.u_V) u_max = std::max(u_max, std::abs(u));
  for (const auto& v : validation_logs)  // the logs fitted are checked with the others below
    if (const auto problem = detail::CheckPressuresAboveExhaust(v.log, v.name, initial))
      return fail(IdentifyStatus::kInvalidInput, problem->message);
  std::vector<PreparedLog> prepared;
  prepared.reserve(logs.size());
  for (const auto& log : logs) {
    prepared.push_back(detail::Prepare(log, initial, options));
    if (const auto problem = detail::CheckLog(prepared.back(), initial, /*need_motion=*/true))
      return fail(problem->excitation ? IdentifyStatus::kInsufficientExcitation
                                      : IdentifyStatus::kInvalidInput,
                  problem->message);
  }
  result.valve_lag_s = asked.valve_lag_s;  // the fitted one once fitted
  for (const auto& log : logs) {  // formats.md: mass_kg is the operator's; without it, say so
    if (log.log.mass_kg) continue;
    char prior[96];  // the numbers only: a log's path has no length limit
    std::snprintf(prior, sizeof prior, "%g kg (+-%g %%)", initial.mechanics.mass_kg,
                  100.0 * options.mass_prior_rel);
    result.mass_prior_note += (result.mass_prior_note.empty() ? "" : "; ") + log.name +
                              " gives no mass_kg: its mass prior is the initial model's " + prior;
  }
  bool has_negative = false, has_positive = false;
  for (const auto& log : logs)
    for (double u : log.log.u_V) has_negative |= u < 0.0, has_positive |= u > 0.0;

  // 1. Equation error and the flow degree.
  const detail::EquationErrorResult ee =
      detail::FitEquationError(prepared, bench, initial, u_max, options);
  result.degree_cv_rms = ee.cv_rms;
  result.flow_degree = ee.degree;
  if (!ee.ok) return fail(IdentifyStatus::kRankDeficient, ee.message);
  const detail::Scaling scaling = detail::MakeScaling(initial, u_max, ee.degree);
  if (std::getenv("PNEUMO_IDENTIFY_VERBOSE") != nullptr) {
    std::fprintf(stderr, "equation error: degree %d k %.5f rms %.4g b %.5g F %.5g V0 %.4g %.4g\n",
                 ee.degree, ee.parameters.k, ee.rms, detail::ViscousOf(scaling, ee.parameters),
                 detail::DryFrictionOf(scaling, ee.parameters), ee.parameters.dead_volume[0],
                 ee.parameters.dead_volume[1]);
    for (std::size_t l = 0; l < prepared.size(); ++l)
      std::fprintf(stderr, "  log %zu: mass %.5g, %zu of %zu intervals sliding, v from %s (lag %.3g s)\n", l,
                   ee.parameters.mass[l] * prepared[l].mass_prior_kg, prepared[l].sliding_intervals,
                   prepared[l].n - 1, prepared[l].measured_velocity_used ? "log" : "y", prepared[l].velocity_lag_s);
    const model::Model em = detail::ModelOf(initial, scaling, ee.parameters, priors_of(prepared));
    for (int c = 0; c < 2; ++c) {
      const auto& f = c == 0 ? em.flow.P : em.flow.N;
      std::fprintf(stderr, "  flow %c phi:", c == 0 ? 'P' : 'N');
      for (double v : f.phi_kg_per_s) std::fprintf(stderr, " %.5g", v);
      std::fprintf(stderr, "\n   psi+:");
      for (double v : f.psi_pos_kg_per_s_V) std::fprintf(stderr, " %.5g", v);
      std::fprintf(stderr, "\n   psi-:");
      for (double v : f.psi_neg_kg_per_s_V) std::fprintf(stderr, " %.5g", v);
      std::fprintf(stderr, "\n");
    }
  }

  // 2. Output error (with one valve benched, the other tied to it: output_error.cpp).
  bool benched[2] = {false, false};
  for (const auto& b : bench) benched[b.chamber] = true;
  if (benched[0] != benched[1] && options.valve_prior_rel > 0.0) {
    char note[200];
    std::snprintf(note, sizeof note,
                  "chamber %c's flows tied to valve %c's bench within %.3g %% (one valve of the type "
                  "benched, --valve-prior)",
                  benched[0] ? 'N' : 'P', benched[0] ? 'P' : 'N', 100.0 * options.valve_prior_rel);
    result.valve_prior_note = note;
  }
  detail::Parameters start = ee.parameters;
  start.valve_lag_ms = 1e3 * options.valve_lag_s;
  // Owned here so that it goes before the logs are prepared again (its residuals point at them).
  auto fit = std::make_unique<detail::OutputErrorFit>(prepared, bench, initial, scaling, start, options);
  // With the degree chosen from the data: when the information at the start is already singular
  // in flow coefficients of degree >= 2 only, the fit ends so at its solution too (on all eight
  // held-out configurations the two agree), so the degree is lowered without it (IdentifyWith).
  // Probed from degree 4, where such a fit costs the most (issue 12's benchmark with the lag
  // fitted: degree 5, 5.4 s of 11) and where the held-out fits were deficient; the probe costs
  // ~0.15 s there, a tenth of a fit.
  std::vector<std::string> log_names;
  for (const auto& p : prepared) log_names.push_back(p.name);
  const auto names = detail::ParameterNames(ee.degree, free_volumes, fit_lag, log_names);
  if (options.flow_degree == 0 && options.compute_covariance && ee.degree >= 4) {
    // Weighted by the residual scales the fit is built with (each channel's noise floor; Solve
    // then raises them to the residuals' level). Raised first, the probe also fired on a fit
    // (one log, no bench, volumes free) whose solution is full rank: it stays on the weights
    // with which it agreed on every held-out fit.
    std::vector<WeakDirection> weak =
        WeakDirectionsOf(fit->ComputeStatistics(/*with_covariance=*/false), names);
    if (WeakOnlyInHighFlowCoefficients(weak)) {
      result.weak_directions = std::move(weak);
      result.rank_deficient_at_start = true;
      return fail(IdentifyStatus::kRankDeficient,
                  "rank deficient at the start of the output-error fit, in flow coefficients of "
                  "degree 2 and above only (not fitted)");
    }
  }
  const detail::SolveReport report = fit->Solve();
  const std::size_t segment_count = fit->segment_count();
  result.iterations = report.iterations;
  result.initial_cost = report.initial_cost;
  result.final_cost = report.final_cost;
  result.solve_time_s = report.time_s;
  const detail::Parameters P = fit->parameters();
  const std::vector<double> priors = priors_of(prepared);
  result.model = detail::ModelOf(initial, scaling, P, priors);

  // 3. Statistics.
  const detail::Statistics st = fit->ComputeStatistics();
  fit.reset();
  result.condition_number = st.condition_number;
  std::vector<double> values{P.k};
  std::vector<double> to_si{1.0};
  const int n = ee.degree + 1;
  for (int c = 0; c < 2; ++c)
    for (int part = 0; part < 3; ++part)
      for (int j = 0; j < n; ++j) {
        values.push_back(P.flow[c][part * n + j] * scaling.part_scale(part));
        to_si.push_back(scaling.part_scale(part));
      }
  const auto& g = initial.geometry;
  if (free_volumes) {
    values.push_back(result.model.geometry.dead_volume_P_m3);
    to_si.push_back(g.area_P_m2 * g.stroke_m);
    values.push_back(result.model.geometry.dead_volume_N_m3);
    to_si.push_back(g.area_N_m2 * g.stroke_m);
  }
  if (fit_lag) {
    values.push_back(P.valve_lag_ms);
    to_si.push_back(1.0);
  }
  values.push_back(result.model.mechanics.viscous_N_s_per_m);
  to_si.push_back(scaling.force_scale_N / scaling.velocity_scale_m_s);
  values.push_back(result.model.mechanics.dry_friction_N);
  to_si.push_back(scaling.force_scale_N);
  for (std::size_t l = 0; l < prepared.size(); ++l) {
    values.push_back(P.mass[l] * priors[l]);
    to_si.push_back(priors[l]);
  }
  PNEUMO_CHECK(values.size() == names.size() && st.std_dev.size() == names.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    result.parameters.push_back({names[i], values[i], st.std_dev[i] * to_si[i]});
  if (st.covariance_ok) {
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t j = i + 1; j < names.size(); ++j) {
        const double rho = st.correlation(Eigen::Index(i), Eigen::Index(j));
        if (std::abs(rho) >= options.correlation_threshold)
          result.correlations.push_back({names[i], names[j], rho});
      }
    std::sort(result.correlations.begin(), result.correlations.end(),
              [](const Correlation& a, const Correlation& b) { return std::abs(a.rho) > std::abs(b.rho); });
    if (result.correlations.size() > options.max_correlations)
      result.correlations.resize(options.max_correlations);
  }
  result.weak_directions = WeakDirectionsOf(st, names);

  // 4. Fit figures, the box: u through the fitted lag from here on.
  if (fit_lag) {
    result.valve_lag_s = 1e-3 * P.valve_lag_ms;
    result.valve_lag_estimated = true;
    result.valve_lag_at_range_end = P.valve_lag_ms >= detail::kLargestValveLagMs - 1e-6;
    for (const ParameterEstimate& e : result.parameters)
      if (e.name == "valve_lag_ms") result.valve_lag_sd_s = 1e-3 * e.std_dev;
    options.valve_lag_s = result.valve_lag_s;
    options.estimate_valve_lag = false;
    for (std::size_t l = 0; l < logs.size(); ++l) prepared[l] = detail::Prepare(logs[l], initial, options);
  }
  std::vector<double> masses, mass_std;
  const std::size_t first_mass = names.size() - prepared.size();
  for (std::size_t l = 0; l < logs.size(); ++l) {
    LogFit f = EvaluateFit(result.model, logs[l], values[first_mass + l], options);
    f.mass_prior_kg = prepared[l].mass_prior_kg;  // the fit's (EvaluateFit's is the model's)
    f.mass_std_kg = result.parameters[first_mass + l].std_dev;
    masses.push_back(f.mass_kg);
    mass_std.push_back(f.mass_std_kg);
    result.logs.push_back(std::move(f));
  }
  for (const auto& v : validation_logs)
    result.validation.push_back(EvaluateFit(result.model, v, std::nullopt, options));
  const std::size_t ib = names.size() - prepared.size() - 2;
  result.box = detail::DeriveBox(result.model, prepared, bench, masses, mass_std,
                                 result.parameters[ib].std_dev, result.parameters[ib + 1].std_dev,
                                 ee, u_max, options.phi_bound == PhiBound::kAbsolute);
  ApplyCoverage(&result, prepared, bench, initial, options.coverage,
                options.phi_bound == PhiBound::kAbsolute);
  result.breakaway_ratio = detail::BreakawayRatio(result.model, prepared, masses);
  result.friction_rate = detail::DeriveFrictionRate(
      result.model, prepared, masses, result.breakaway_ratio * result.model.mechanics.dry_friction_N);
  // The box's friction rate from the data (fit.friction_rate); the default stays when the logs
  // have too few sliding samples to tell.
  if (result.friction_rate.samples > 0 && std::isfinite(result.friction_rate.rate_N_per_s) &&
      result.friction_rate.rate_N_per_s >= 0.0)
    result.box.dry_friction_rate_N_per_s = result.friction_rate.rate_N_per_s;

  // 5. Status.
  std::ostringstream msg;
  if (!report.converged) {
    result.status = IdentifyStatus::kNotConverged;
    msg << "the output-error fit did not converge: " << report.message;
  } else if (!st.covariance_ok && options.compute_covariance) {
    result.status = IdentifyStatus::kRankDeficient;
    msg << st.message << ";";
    if (!has_negative) msg << " u is never negative (psi_neg of P and psi_pos of N are not excited);";
    if (!has_positive) msg << " u is never positive (psi_pos of P and psi_neg of N are not excited);";
    msg << " poorly identifiable directions:";
    for (const auto& w : result.weak_directions) {
      msg << " [";
      for (std::size_t i = 0; i < w.components.size(); ++i)
        msg << (i ? ", " : "") << w.components[i].first;
      msg << "]";
    }
  } else {
    result.status = IdentifyStatus::kConverged;
    msg << "converged in " << report.iterations << " iterations (" << segment_count
        << " segments, flow degree " << ee.degree << ")";
  }
  result.message = msg.str();
  result.model.fit = ResultToJson(result).at("fit");
  // The stiction the logs show: what the validation's model plant breaks loose at.
  result.model.fit["breakaway_friction_N"] = result.breakaway_ratio * result.model.mechanics.dry_friction_N;
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& l : logs) inputs.push_back({{"role", "log"}, {"name", l.name}, {"sha256", l.sha256}});
  for (const auto& f : flows) inputs.push_back({{"role", "flow"}, {"name", f.name}, {"sha256", f.sha256}});
  for (const auto& v : validation_logs)
    inputs.push_back({{"role", "validation"}, {"name", v.name}, {"sha256", v.sha256}});
  result.model.provenance = {
      {"tool", "pneumo identify"},
      {"version", PNEUMO_VERSION},
      {"inputs", inputs},
      {"options",
       {{"flow_degree", options.flow_degree}, {"max_flow_degree", options.max_flow_degree},
        {"degree_tolerance", options.degree_tolerance}, {"cv_folds", options.cv_folds},
        {"dead_volumes", ToString(options.dead_volumes)}, {"phi_bound", ToString(options.phi_bound)},
        {"autodiff_segments", options.autodiff_segments},
        {"segment_length_s", options.segment_length_s},
        {"integration_step_s", options.integration_step_s},
        {"huber_threshold", options.huber_threshold}, {"mass_prior_rel", options.mass_prior_rel},
        {"sliding_velocity_fraction", options.sliding_velocity_fraction},
        {"flow_bench_rel_sigma", options.flow_bench_rel_sigma},
        {"valve_prior_rel", options.valve_prior_rel},
        {"valve_lag_s", asked.valve_lag_s}, {"estimate_valve_lag", asked.estimate_valve_lag},
        {"valve_lag_estimate", !asked.estimate_valve_lag ? "none"
                               : fit_lag ? "joint" : "scan"},
        {"valve_lag_start_s", fit_lag ? start.valve_lag_ms * 1e-3 : asked.valve_lag_s},
        {"max_iterations", options.max_iterations},
        {"function_tolerance", options.function_tolerance},
        {"prediction_horizon_s", options.prediction_horizon_s}}}};
  return result;
}


// IdentifyOnce, the degree lowered while the fit is rank deficient only in the high-order flow
// coefficients (the degree chosen from the data, not given).
IdentifyResult IdentifyWith(const std::vector<NamedLog>& logs, const model::Model& initial,
                            const std::vector<NamedFlow>& flows, const IdentifyOptions& options,
                            const std::vector<NamedLog>& validation_logs) {
  IdentifyResult r = IdentifyOnce(logs, initial, flows, options, validation_logs);
  if (options.flow_degree != 0) return r;
  const std::vector<double> cv_rms = r.degree_cv_rms;
  const int chosen = r.flow_degree;
  IdentifyOptions lower = options;
  std::string note;  // every lowered degree's weak coefficients
  while (WeakOnlyInHighFlowCoefficients(r) && r.flow_degree > 1) {
    std::string weak;
    for (const WeakDirection& w : r.weak_directions)
      for (const auto& c : w.components)
        if (weak.find(c.first) == std::string::npos) weak += (weak.empty() ? "" : ", ") + c.first;
    const int from = r.flow_degree;
    note += (note.empty() ? "" : "; ") + std::string("degree ") + std::to_string(from) +
            " rank deficient in " + weak + (r.rank_deficient_at_start ? " (at the fit's start)" : "");
    lower.max_flow_degree = from - 1;
    r = IdentifyOnce(logs, initial, flows, lower, validation_logs);
    r.degree_cv_rms = cv_rms;
    r.flow_degree_lowered_from = chosen;
    r.flow_degree_note = note;
  }
  if (r.flow_degree_lowered_from != 0 && r.model.fit.is_object()) {
    const nlohmann::json fit = ResultToJson(r).at("fit");
    r.model.fit["degree_cv_rms"] = fit.at("degree_cv_rms");
    r.model.fit["flow_degree_lowered"] = fit.at("flow_degree_lowered");
    if (r.model.provenance.contains("options"))  // what was asked, not the lowered bound
      r.model.provenance["options"]["max_flow_degree"] = options.max_flow_degree;
  }
  return r;
}

// Relative sd of the two dead volumes in an estimate with them free (NaN when unknown), and
// whether a poorly identifiable direction leans on one.
struct VolumeSpread {
  double rel_sd[2]{std::nan(""), std::nan("")};
  bool in_weak_direction{};
};

VolumeSpread SpreadOfVolumes(const IdentifyResult& r) {
  VolumeSpread s;
  for (const ParameterEstimate& p : r.parameters) {
    const int c = p.name == "dead_volume_P_m3" ? 0 : p.name == "dead_volume_N_m3" ? 1 : -1;
    if (c >= 0 && p.value > 0.0) s.rel_sd[c] = p.std_dev / p.value;
  }
  for (const WeakDirection& w : r.weak_directions)
    for (const auto& [name, component] : w.components)
      s.in_weak_direction |= name.rfind("dead_volume", 0) == 0 && std::abs(component) >= 0.3;
  return s;
}

std::string Percent(double x) {
  char b[32];
  std::snprintf(b, sizeof b, std::isfinite(x) ? "%.1f %%" : "unknown", 100.0 * x);
  return b;
}

}  // namespace

const char* ToString(PhiBound bound) {
  return bound == PhiBound::kAbsolute ? "absolute" : "relative";
}

const char* ToString(DeadVolumes mode) {
  switch (mode) {
    case DeadVolumes::kAuto: return "auto";
    case DeadVolumes::kFree: return "free";
    case DeadVolumes::kFixed: return "fixed";
  }
  return "?";
}

namespace {

// A fit that only serves another (a lag candidate, a first pass): no covariance, no coverage,
// and dead volumes `auto` fixed (their own decision belongs to the final fit).
IdentifyOptions AuxiliaryFitOptions(const IdentifyOptions& options) {
  IdentifyOptions o = options;
  o.compute_covariance = false;
  o.coverage.enabled = false;
  if (o.dead_volumes == DeadVolumes::kAuto) o.dead_volumes = DeadVolumes::kFixed;
  return o;
}

// The spool lag, when asked to estimate it: a fit at each lag of 0, 1, ..., 6 ms and then at the
// best one's +-0.5 ms (no covariance, no coverage, dead volumes `auto` fixed), scored by the
// logs' simulated-pressure fit (mean % of both chambers, the pressure equations driven by the
// lagged u and the logs' y, v). When no candidate fits, nothing is estimated: the lag-free fit
// and its failure are the result. On four virtual rigs it lands within 1 ms of the rig's lag
// (tests/identify_heldout); a score from the equation-error fits alone did not (it ran to the
// range's end on two rigs).
IdentifyResult IdentifyEstimatingLag(const std::vector<NamedLog>& logs,
                                     const model::Model& initial,
                                     const std::vector<NamedFlow>& flows,
                                     const IdentifyOptions& options,
                                     const std::vector<NamedLog>& validation_logs) {
  IdentifyOptions scan = AuxiliaryFitOptions(options);
  scan.estimate_valve_lag = false;
  constexpr int kLargestCandidateMs = 6;
  std::vector<std::pair<double, double>> scores;  // the candidates that fitted: (lag, score)
  std::optional<double> best;
  double best_lag = 0.0;
  const auto try_lag = [&](double lag_s) {
    scan.valve_lag_s = lag_s;
    const IdentifyResult r = Identify(logs, initial, flows, scan, {});
    if (!r.ok()) return;
    double score = 0.0;
    for (const LogFit& f : r.logs) score += 0.5 * (f.p_P_fit_percent + f.p_N_fit_percent);
    score /= static_cast<double>(r.logs.size());
    if (!std::isfinite(score)) return;
    scores.emplace_back(lag_s, score);
    if (!best || score > *best) best = score, best_lag = lag_s;
  };
  for (int k = 0; k <= kLargestCandidateMs; ++k) try_lag(1e-3 * k);
  const double coarse_best = best_lag;
  for (const double lag_s : {coarse_best - 0.5e-3, coarse_best + 0.5e-3})
    if (lag_s >= 0.0 && best) try_lag(lag_s);
  std::sort(scores.begin(), scores.end());
  IdentifyOptions final_options = options;
  final_options.estimate_valve_lag = false;
  final_options.valve_lag_s = best_lag;
  IdentifyResult r = Identify(logs, initial, flows, final_options, validation_logs);
  if (!best) return r;  // no candidate fitted: nothing was estimated
  r.valve_lag_estimated = true;
  r.valve_lag_scores = scores;
  r.valve_lag_at_range_end = best_lag >= 1e-3 * kLargestCandidateMs;
  if (r.model.fit.is_object() && r.model.fit.contains("valve_lag"))
    r.model.fit["valve_lag"] = ResultToJson(r).at("fit").at("valve_lag");
  if (r.model.provenance.contains("options")) {  // what was asked: the estimate
    r.model.provenance["options"]["estimate_valve_lag"] = true;
    r.model.provenance["options"]["valve_lag_estimate"] = "scan";
  }
  return r;
}

// With the dead volumes fixed, free, or (kAuto) free when the data determine them.
IdentifyResult IdentifyDeadVolumes(const std::vector<NamedLog>& logs, const model::Model& initial,
                                   const std::vector<NamedFlow>& flows,
                                   const IdentifyOptions& options,
                                   const std::vector<NamedLog>& validation_logs) {
  PNEUMO_THROW_UNLESS(options.dead_volume_max_rel_sd > 0.0,
                      "IdentifyOptions: dead_volume_max_rel_sd must be positive");
  const auto& g = initial.geometry;
  char fixed_at[96];
  std::snprintf(fixed_at, sizeof fixed_at, "fixed at the initial model's %.3g / %.3g m^3",
                g.dead_volume_P_m3, g.dead_volume_N_m3);
  if (options.dead_volumes != DeadVolumes::kAuto) {
    IdentifyResult r = IdentifyWith(logs, initial, flows, options, validation_logs);
    r.dead_volumes_estimated = options.dead_volumes == DeadVolumes::kFree;
    r.dead_volumes_note = r.dead_volumes_estimated ? "estimated (--dead-volumes free)"
                                                   : std::string(fixed_at) + " (--dead-volumes fixed)";
    r.model.fit["dead_volumes"] = {{"mode", ToString(options.dead_volumes)},
                                   {"estimated", r.dead_volumes_estimated},
                                   {"note", r.dead_volumes_note}};
    return r;
  }
  IdentifyOptions free_options = options;
  free_options.dead_volumes = DeadVolumes::kFree;
  IdentifyResult free = IdentifyWith(logs, initial, flows, free_options, validation_logs);
  const VolumeSpread s = SpreadOfVolumes(free);
  // A free fit can trade the volumes against a flow where no data reach (psi < 0 near supply,
  // one log without a bench): a model every reader refuses determines nothing.
  std::string unreadable;
  if (free.ok()) {
    try {
      (void)model::ModelFromJson(model::ToJson(free.model), "the fitted model");
    } catch (const std::exception& e) {
      unreadable = e.what();
    }
  }
  const bool determined = free.ok() && unreadable.empty() && !s.in_weak_direction &&
                          s.rel_sd[0] < options.dead_volume_max_rel_sd &&
                          s.rel_sd[1] < options.dead_volume_max_rel_sd;
  const std::string spread = "sd " + Percent(s.rel_sd[0]) + " / " + Percent(s.rel_sd[1]);
  IdentifyResult r;
  if (determined || free.status == IdentifyStatus::kInvalidInput ||
      free.status == IdentifyStatus::kInsufficientExcitation) {
    r = std::move(free);
    r.dead_volumes_estimated = determined;
    r.dead_volumes_note = determined ? "estimated: the logs determine them (" + spread + ")" : "";
  } else {
    IdentifyOptions fixed_options = options;
    fixed_options.dead_volumes = DeadVolumes::kFixed;
    r = IdentifyWith(logs, initial, flows, fixed_options, validation_logs);
    r.dead_volumes_note =
        !unreadable.empty()
            ? std::string(fixed_at) + ": the fit with them free (" + spread +
                  ") breaks a rule of pneumo.model/1 where the data do not reach (" + unreadable + ")"
            : std::string(fixed_at) + ": the logs do not determine them (" + spread +
                  (s.in_weak_direction ? ", in a poorly identifiable direction" : "") +
                  (free.ok() ? "" : std::string(", the fit with them free: ") + ToString(free.status)) +
                  ")";
  }
  r.model.fit["dead_volumes"] = {{"mode", "auto"},
                                 {"estimated", r.dead_volumes_estimated},
                                 {"note", r.dead_volumes_note}};
  return r;
}


// The lag fitted with the model, the degree chosen from the data: a first pass at a low fixed
// degree finds the lag, where the degree is then chosen and the final fit starts.
IdentifyResult IdentifyFittingLagFirst(const std::vector<NamedLog>& logs,
                                       const model::Model& initial,
                                       const std::vector<NamedFlow>& flows,
                                       const IdentifyOptions& options,
                                       const std::vector<NamedLog>& validation_logs) {
  IdentifyOptions first = AuxiliaryFitOptions(options);
  // The pass gives only the lag's start, and the final fit refines it: a relative cost change of
  // 1e-5 leaves it within 1e-4 ms of where 1e-7 does, in half the iterations (issue 12's
  // benchmark case: 27 instead of 61).
  first.function_tolerance = std::max(options.function_tolerance, 1e-5);
  first.flow_degree = std::min(options.valve_lag_first_pass_degree, options.max_flow_degree);
  const IdentifyResult pass = IdentifyDeadVolumes(logs, initial, flows, first, {});
  IdentifyOptions final_options = options;
  // A pass that did not converge (or failed) gives no start: the final fit starts where asked.
  const bool found = pass.status == IdentifyStatus::kConverged && pass.valve_lag_estimated &&
                     std::isfinite(pass.valve_lag_s);
  if (found) final_options.valve_lag_s = std::clamp(pass.valve_lag_s, 0.0, detail::kLargestValveLagS);
  IdentifyResult r = IdentifyDeadVolumes(logs, initial, flows, final_options, validation_logs);
  if (found) {
    r.valve_lag_first_pass_s = pass.valve_lag_s;
  } else {  // the first pass did not reach the lag: started where asked, and said so
    char start[48];
    std::snprintf(start, sizeof start, "%.3g ms", 1e3 * FittedLagStart(options));
    r.valve_lag_first_pass_note = "the first pass at flow degree " + std::to_string(first.flow_degree) +
                                  " gave no lag (" + ToString(pass.status) + ": " + pass.message +
                                  "): the degree was chosen and the final fit started at " + start;
  }
  if (r.model.fit.is_object() && r.model.fit.contains("valve_lag"))
    r.model.fit["valve_lag"] = ResultToJson(r).at("fit").at("valve_lag");
  if (found && r.model.provenance.contains("options")) {  // what was asked: the start before the pass
    auto& o = r.model.provenance["options"];
    o["valve_lag_s"] = options.valve_lag_s;  // as asked (the final fit started at the pass's)
    o["valve_lag_start_s"] = FittedLagStart(options);
    o["valve_lag_first_pass_degree"] = first.flow_degree;
    o["valve_lag_first_pass_s"] = pass.valve_lag_s;
  }
  return r;
}

}  // namespace

IdentifyResult Identify(const std::vector<NamedLog>& logs, const model::Model& initial,
                        const std::vector<NamedFlow>& flows, const IdentifyOptions& options,
                        const std::vector<NamedLog>& validation_logs) {
  if (options.estimate_valve_lag && options.valve_lag_estimate == ValveLagEstimate::kScan)
    return IdentifyEstimatingLag(logs, initial, flows, options, validation_logs);
  PNEUMO_THROW_UNLESS(options.valve_lag_first_pass_degree >= 0 &&
                          options.valve_lag_first_pass_degree <= 5,
                      "IdentifyOptions: valve_lag_first_pass_degree in 0..5");
  if (detail::FitsValveLag(options) && options.flow_degree == 0 &&
      options.valve_lag_first_pass_degree > 0)
    return IdentifyFittingLagFirst(logs, initial, flows, options, validation_logs);
  return IdentifyDeadVolumes(logs, initial, flows, options, validation_logs);
}

}  // namespace pneumo::identify
