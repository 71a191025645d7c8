// Identification of the actuator model (eq. 1-4 of the paper, `pneumo.model/1`) from rig logs.
//
// What is estimated, shared by all logs: the flow polynomials phi, psi_pos, psi_neg of eq. 2 for
// each chamber (one degree for all six, chosen from the data), the polytropic k in [1, 1.4],
// viscous b and Coulomb dry friction, optionally the dead volumes. Per log: the moving mass, with
// the log's `mass_kg` as a weak prior (default relative sd 0.5: a wrong prior barely moves it).
// Taken as measured from the initial model: areas, stroke, r, T, supply/exhaust pressures and
// F_ext; its other values are only first guesses.
//
// How (see identify/src for details):
//  1. Signals: local-polynomial (Savitzky-Golay) smoothing and derivatives on the logs' times.
//     The log's `v` column is used only when it is not a lagged (filtered) derivative of `y`.
//  2. Equation error: the pressure equations are linear in the flow coefficients (and V0/k) for a
//     fixed k, so k is found by a 1-D search on [1, 1.4] around a linear LS; the mechanics are a
//     linear LS for masses, b and F_dry on sliding samples. The flow degree is the smallest in
//     [1, max_flow_degree] whose blocked cross-validated simulation RMS is within
//     `degree_tolerance` of the best degree's: each fold's equation-error flows drive the
//     pressure equations (the log's u, y, v) over the whole log, scored on that fold's samples.
//  3. Output error in Ceres: multiple shooting over segments of about `segment_length_s`; eq. 1-4
//     integrated by RK4 inside the residual (Jacobian by forward sensitivities of the RK4
//     steps), continuity residuals between segments, a Huber loss on every sample, bounds,
//     psi >= 0 and dq/dp <= 0 penalties on a pressure grid over the visited range, flow-bench
//     residuals when given. Friction is handled without smoothing: a sample interval where the
//     velocity keeps one sign with |v| above `sliding_velocity_fraction` of the 95th percentile
//     of |v| is "sliding" and gets the full 4-state model with F_f = F_dry sgn(v); the other
//     intervals (stuck, reversing, creeping, at an end stop) get the pressure equations only,
//     driven by the measured y and v (a cubic Hermite of y with slopes v). So the
//     fit sees exactly the model's Coulomb law where it is defined and no friction guess near v=0.
//  4. Statistics: an eigen-analysis of the Schur-reduced information of the shared parameters
//     for poorly identifiable directions; their covariance as that information inverted (or,
//     option, by ceres::Covariance: the same matrix), scaled by the residual variance,
//     per-log fit figures, a data-derived uncertainty box.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pneumo/identify/coverage.hpp"
#include "pneumo/model/box.hpp"
#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/params.hpp"

namespace pneumo::identify {

// A log and the name used in messages and reports (usually its path).
struct NamedLog {
  std::string name;
  model::RigLog log;
  std::string sha256;  // of the file, for provenance (empty: not recorded)
};

enum class FlowChamber { kP, kN, kBoth };

// Flow-bench data (`pneumo.flow/1`); its u column is the valve's own input w.
struct NamedFlow {
  std::string name;
  model::FlowMeasurements flow;
  FlowChamber chamber{FlowChamber::kBoth};
  std::string sha256;
};

// Which chamber a flow file describes, from its `valve` or `chamber` metadata (P or N);
// kBoth when it says nothing (the paper's two servodistributors are the same). Throws
// std::invalid_argument naming the file for any other value.
FlowChamber ChamberOfFlow(const model::FlowMeasurements& flow, const std::string& name);

// Dead volumes: estimated, fixed at the initial model's values, or (kAuto) estimated when the
// data determine them — the fit's covariance gives each a relative sd under
// dead_volume_max_rel_sd and no poorly identifiable direction leans on one — else fixed, saying
// why. Wrong fixed volumes bias k (k absorbs a volume error).
enum class DeadVolumes { kAuto, kFree, kFixed };
enum class ValveLagEstimate { kJoint, kScan };
const char* ToString(DeadVolumes mode);

enum class PhiBound { kRelative, kAbsolute };
const char* ToString(PhiBound bound);

struct IdentifyOptions {
  int flow_degree{0};             // 0: choose from the data in [1, max_flow_degree]
  int max_flow_degree{5};
  double degree_tolerance{0.002};  // relative excess of CV RMS over the best that is accepted
  int cv_folds{5};                // contiguous blocks of every log
  DeadVolumes dead_volumes{DeadVolumes::kFixed};  // kAuto is not yet the default: see README
  double dead_volume_max_rel_sd{0.1};
  double segment_length_s{0.15};  // multiple-shooting segment length
  // Largest RK4 step inside the residuals and simulations; shorter where the start model's
  // local rates need it (h lambda <= 1).
  double integration_step_s{4.0e-3};
  double huber_threshold{2.5};        // in units of each channel's residual scale
  double mass_prior_rel{0.5};         // relative sd of the mass prior
  double sliding_velocity_fraction{0.1};
  // Bench accuracy relative to the file's largest |qm|; 0: estimated from the bench's own scatter
  // (1 % when it has too few points per input for that).
  double flow_bench_rel_sigma{0.0};
  // One valve benched: the other valve is of the same type and differs a little, so the
  // unbenched chamber's flow functions can be tied to the benched one's (in each valve's own
  // input) with this relative difference (of each part's peak, at each pressure of the bench),
  // in the output-error fit. 0 (the default): no tie. Not the default yet: on the README's
  // one-bench example a 5 % tie widens the logs-derived box (the logs disagree with it there).
  double valve_prior_rel{0.0};
  // The box's leakage bound. kRelative (the default for now: README, identify): phi_rel, the
  // near-null flow error relative to the peak |phi|, which the box's readers apply relative to
  // |phi(p)| and so to nothing near phi's root. kAbsolute: phi_abs_kg_per_s (formats.md), per
  // chamber the bench's largest leakage error plus an interpolation margin, or, for a chamber
  // without bench, the logs' near-null flow error per 1 bar band; phi_rel 0.
  PhiBound phi_bound{PhiBound::kRelative};
  // First-order lag of the valves' spools [s]: the flow functions are static, so the logs' u
  // drives them through dx/dt = (u - x) / lag, as its mean over each sample interval. 0: none
  // (u itself). A 2 ms lag ignored biases the near-null flow by ~0.05 g/s on the virtual rig,
  // enough to move a held pressure by bars (README, held-out fidelity).
  double valve_lag_s{0.0};
  // Estimate valve_lag_s from the logs instead (starting from valve_lag_s, or 2 ms when 0).
  bool estimate_valve_lag{false};
  // How: kScan (--valve-lag-ms auto) fits at each candidate lag of 0-6.5 ms and keeps the one
  // whose fit simulates the logs' pressures best (about ten fits' time; identify.cpp). kJoint
  // (--valve-lag-ms fit) makes the lag one more parameter of the output-error fit, in [0, 20]
  // ms: one fit's time, with its standard deviation (README: where it falls short of the scan).
  ValveLagEstimate valve_lag_estimate{ValveLagEstimate::kScan};
  // kJoint with the flow degree chosen from the data: a first fit at this flow degree (no
  // covariance, coverage or held-out logs) finds the lag, then the degree is chosen and the final
  // fit started at it. The equation error's degree depends on the lag: chosen at a start 0.5 ms
  // off the rig's it was 4 instead of 1 on a 50/25 mm rig, whose fit then took 531 iterations
  // (README). 0: no first pass.
  int valve_lag_first_pass_degree{2};
  // Segment residuals differentiated by Ceres' autodiff (jets through eq. 1-4 and the RK4 steps)
  // instead of the analytic forward sensitivities: the same Jacobian, about ten times slower.
  bool autodiff_segments{false};
  int max_iterations{60};
  double function_tolerance{1e-7};  // Ceres: stop when |d cost| / cost falls below this
  int num_threads{2};
  bool compute_covariance{true};
  // Standard deviations from the reduced information of the shared parameters (segment states
  // eliminated) inverted directly; true: by ceres::Covariance (sparse QR of the whole Jacobian),
  // the same matrix (tested) at about 1.3 s more on issue 12's benchmark case.
  bool ceres_covariance{false};
  double prediction_horizon_s{0.2};
  double correlation_threshold{0.95};
  std::size_t max_correlations{20};
  // What the data cannot tell: coverage of the (u, p) plane against the operating trajectory,
  // the box widened where it is missing (coverage.hpp).
  CoverageOptions coverage;
};

enum class IdentifyStatus {
  kConverged,
  kNotConverged,            // the solver stopped without meeting its tolerances
  kRankDeficient,           // fitted, but some parameter directions are not determined
  kInsufficientExcitation,  // a log with constant u or no motion
  kInvalidInput,            // inconsistent inputs (no logs, wrong supply pressure, too short ...)
};
const char* ToString(IdentifyStatus status);

// Initializes the solver's logging (glog, under Ceres) once per process, quietly: errors only,
// to stderr, no log files. Without it Ceres opens stderr with "WARNING: Logging before
// InitGoogleLogging()". For main(); `program` is argv[0].
void InitSolverLogging(const char* program);

// Each Ceres solve allocates its Jacobian and its copies afresh (tens of MB on issue 12's case),
// which glibc maps and unmaps every time, page faults and zeroing included: 13 % of that
// identification's wall time. For main(): keeps freed memory in the process for the next solve
// (a process-wide malloc setting, so a library does not make it on its own). No-op off glibc.
void KeepSolverMemory();

// Fit figures of one log: NRMSE fit % = 100 (1 - |x_model - x| / |x - mean x|).
struct LogFit {
  std::string name;
  std::size_t samples{};
  double mass_kg{};          // identified (held-out logs: equation-error estimate, b, F fixed)
  double mass_std_kg{};      // NaN when not available
  double mass_prior_kg{};
  double p_P_fit_percent{};  // pressure equations driven by the log's u, y, v
  double p_N_fit_percent{};
  double position_fit_percent{};  // prediction_horizon_s ahead, from the measured state
};

struct ParameterEstimate {
  std::string name;  // SI unless the name says otherwise; flow coefficients in the z basis
  double value{};
  double std_dev{};  // NaN when not available
};

struct Correlation {
  std::string a, b;
  double rho{};
};

// A direction of the shared parameters (scaled so that each has unit information) along which
// the data carry little information: relative eigenvalue and the largest components.
struct WeakDirection {
  double relative_eigenvalue{};
  std::vector<std::pair<std::string, double>> components;
};

struct IdentifyResult {
  IdentifyStatus status{IdentifyStatus::kInvalidInput};
  std::string message;
  model::Model model;  // the identified model, with `fit` and `provenance` filled
  model::UncertaintyBox box;  // data-derived, widened where the coverage is missing
  Coverage coverage;          // written into the model as fit.coverage
  // Stiction: the 99 % quantile of the holding force while the carriage is stuck, over the
  // Coulomb level (>= 1); written into the model as fit.breakaway_friction_N.
  double breakaway_ratio{1.0};
  // Whether the dead volumes were estimated, and why (or why not), e.g. "estimated (sd 1.8 % /
  // 0.7 %)" or "fixed at the initial model's 1e-05 / 1e-05 m^3: the logs do not determine them
  // (sd 41 % / 63 %)".
  bool dead_volumes_estimated{false};
  std::string dead_volumes_note;
  // The logs without `# mass_kg` and the prior their mass then started from; empty when all give it.
  std::string mass_prior_note;
  // With one valve benched: which chamber was tied to the benched valve's flows, and how closely.
  std::string valve_prior_note;
  // The spool lag the logs' u went through (IdentifyOptions::valve_lag_s or its estimate), and
  // when estimated each candidate's score: the logs' mean simulated-pressure fit [%].
  double valve_lag_s{};
  bool valve_lag_estimated{false};
  std::vector<std::pair<double, double>> valve_lag_scores;  // (lag [s], fit [%])
  // Fitted with the model (--valve-lag-ms fit): the lag's standard deviation [s] (NaN otherwise,
  // or without covariance).
  double valve_lag_sd_s{std::nan("")};
  // The estimate is the largest candidate's (6 ms) or beyond it, or at the joint fit's 20 ms
  // bound: the true lag may be longer.
  bool valve_lag_at_range_end{false};
  // Fitted with the model after a first pass (IdentifyOptions::valve_lag_first_pass_degree):
  // the first pass's lag [s], where the degree was chosen and the final fit started; NaN without.
  double valve_lag_first_pass_s{std::nan("")};
  // Why the first pass gave no start (it failed or did not converge), where the final fit then
  // started; empty when its lag was used or no pass ran.
  std::string valve_lag_first_pass_note;
  // The data-derived dry_friction_rate_N_per_s (the box's, and fit.friction_rate): a Stribeck
  // curve F_c + dF exp(-(v/v_s)^2)
  // fitted to the sliding friction they show; the rate is its steepest slope dF sqrt(2/e) / v_s
  // times the 99 % |a| where it bends (dF: the fit's upper 2-sd end, at least the breakaway's
  // excess over F_c). samples 0: not derived.
  struct FrictionRate {
    double rate_N_per_s{}, coulomb_N{}, stribeck_drop_N{}, stribeck_velocity_m_s{},
        acceleration_m_s2{};
    std::size_t samples{};
  } friction_rate;
  int flow_degree{};
  // The degree the cross-validation chose when the fit had to lower it (0: not lowered): the fit
  // at it was rank deficient only in flow coefficients of degree 2 and above; the note names them.
  int flow_degree_lowered_from{0};
  std::string flow_degree_note;
  // Rank deficient already at the output-error fit's start (the equation error's estimate), only
  // in flow coefficients of degree >= 2: the fit was not run (IdentifyWith lowers the degree).
  bool rank_deficient_at_start{false};
  std::vector<double> degree_cv_rms;  // index d - 1 for degree d: CV simulated-pressure RMS [Pa]
  std::vector<LogFit> logs;
  std::vector<LogFit> validation;
  std::vector<ParameterEstimate> parameters;
  std::vector<Correlation> correlations;
  std::vector<WeakDirection> weak_directions;
  double condition_number{};  // of the scaled reduced information
  int iterations{};
  double initial_cost{}, final_cost{};
  double solve_time_s{};
  bool ok() const { return status == IdentifyStatus::kConverged; }
};

// Never throws for bad data: non-convergence, rank deficiency and lack of excitation are
// results. Throws std::invalid_argument only for broken option preconditions.
IdentifyResult Identify(const std::vector<NamedLog>& logs, const model::Model& initial,
                        const std::vector<NamedFlow>& flows, const IdentifyOptions& options,
                        const std::vector<NamedLog>& validation_logs = {});

// The fit figures of `model` on a log. `mass_kg`: the log's mass; nullopt estimates it from the
// log by equation error with the model's flows, b and F_dry fixed.
LogFit EvaluateFit(const model::Model& model, const NamedLog& log,
                   std::optional<double> mass_kg, const IdentifyOptions& options);

// Time series for plots: measured pressures and the pressure equations driven by u, y, v.
struct PressureTrace {
  std::vector<double> t_s, p_P_Pa, p_N_Pa, p_P_model_Pa, p_N_model_Pa;
};
PressureTrace SimulatePressures(const model::Model& model, const model::RigLog& log,
                                const IdentifyOptions& options);

}  // namespace pneumo::identify
