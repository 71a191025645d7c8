// pneumo identify: fit the model (eq. 1-4) to rig logs; writes pneumo.model/1 with fit and
// provenance blocks, optionally a data-derived pneumo.box/1 and gnuplot plots.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "input_checks.hpp"
#include "stage_commands.hpp"
#include "threads.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/identify/report.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::apps {
namespace {


// The logs, each checked against the initial model's stroke (formats.md: y in
// [-stroke/2, +stroke/2]) and supply pressure before any fitting.
std::vector<identify::NamedLog> ReadLogs(const std::vector<std::string>& paths,
                                         const model::Model& initial, const std::string& initial_path) {
  std::vector<identify::NamedLog> out;
  for (const auto& path : paths) {
    out.push_back({path, model::ReadLog(path), identify::Sha256OfFile(path)});
    model::CheckPositionsWithinStroke(out.back().log, path, initial.geometry.stroke_m, initial_path);
    model::CheckPressuresWithinSupply(out.back().log, path, initial.supply_pressure_Pa, initial_path);
  }
  return out;
}

void PrintFit(const char* title, const std::vector<identify::LogFit>& fits) {
  if (fits.empty()) return;
  std::printf("%s\n  %-40s %9s %9s %9s %8s %8s %8s\n", title, "log", "mass[kg]", "sd[kg]",
              "prior", "p_P[%]", "p_N[%]", "y0.2s[%]");
  for (const auto& f : fits)
    std::printf("  %-40s %9.3f %9.3g %9.3g %8.2f %8.2f %8.2f\n", f.name.c_str(), f.mass_kg,
                f.mass_std_kg, f.mass_prior_kg, f.p_P_fit_percent, f.p_N_fit_percent,
                f.position_fit_percent);
}

// What the data cannot tell: the uncovered regions, the widening, the experiment to run.
void PrintCoverage(const identify::Coverage& c) {
  if (!c.assessed) {
    if (!c.operating.empty()) std::printf("coverage: %s\n", c.operating.c_str());
    return;
  }
  std::printf("coverage of the (u, p) plane against the operating trajectory (%zu samples: %s):\n",
              c.operating_samples, c.operating.c_str());
  if (c.uncovered.empty())
    std::printf("  every region that decides the fit is covered by the logs or the bench\n");
  for (const auto& f : c.uncovered) std::printf("  warning: %s\n", f.text.c_str());
  if (!c.widening.empty()) std::printf("  box widened: %s\n", c.widening.c_str());
  if (!c.suggestion.empty())
    std::printf("  suggested experiment: %s\n    (%s)\n", c.suggestion.c_str(),
                c.suggestion_note.c_str());
}

}  // namespace

void CheckIdentifyFilesApart(const IdentifyArgs& args) {
  std::vector<CommandPath> inputs = {{args.initial_path, "the --initial model"},
                                     {args.trajectory_path, "the --trajectory file"},
                                     {args.operating_gains_path, "the --operating-gains file"}};
  for (const std::string& path : args.logs) inputs.push_back({path, "a log being fitted"});
  for (const std::string& path : args.validate_on) inputs.push_back({path, "a --validate-on log"});
  for (const std::string& path : args.flows) inputs.push_back({path, "a --flow bench file"});
  CheckOutputsApart(inputs, {{args.output, "--output"},
                             {args.box_out, "--box-out"},
                             {args.plot_dir, "--plot", /* directory = */ true}});
}

void CheckIdentifyOutputs(const IdentifyArgs& args) {
  CheckOutput("--output", args.output);
  if (!args.box_out.empty()) CheckOutput("--box-out", args.box_out);
  if (!args.plot_dir.empty()) CheckOutputDirectory("--plot", args.plot_dir);
}

void SetValveLag(const std::string& text, identify::IdentifyOptions* options) {
  if (text == "auto" || text == "fit") {
    options->estimate_valve_lag = true;
    options->valve_lag_estimate =
        text == "fit" ? identify::ValveLagEstimate::kJoint : identify::ValveLagEstimate::kScan;
    return;
  }
  std::size_t used = 0;
  double lag_ms = std::nan("");
  try {
    lag_ms = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || !(lag_ms >= 0.0 && lag_ms <= 100.0))
    throw CLI::ValidationError("--valve-lag-ms",
                               "'" + text + "' is neither a lag in [0, 100] ms nor auto or fit");
  options->valve_lag_s = 1e-3 * lag_ms;
}

int RunIdentify(const IdentifyArgs& args) {
  // Every input and every output before the fit: a failing command leaves its outputs as they were.
  CheckIdentifyFilesApart(args);
  const model::Model initial = model::ReadModel(args.initial_path);
  const auto logs = ReadLogs(args.logs, initial, args.initial_path);
  const auto validation = ReadLogs(args.validate_on, initial, args.initial_path);
  CheckIdentifyOutputs(args);
  std::vector<identify::NamedFlow> flows;
  for (const auto& path : args.flows) {
    identify::NamedFlow f{path, model::ReadFlow(path), identify::FlowChamber::kBoth,
                          identify::Sha256OfFile(path)};
    f.chamber = identify::ChamberOfFlow(f.flow, path);
    flows.push_back(std::move(f));
  }
  identify::IdentifyOptions options;
  options.coverage.enabled = !args.no_coverage;
  if (!args.trajectory_path.empty()) {
    options.coverage.trajectory = model::ReadTrajectory(args.trajectory_path);
    options.coverage.trajectory_name = args.trajectory_path;
    CheckTrajectoryFits(*options.coverage.trajectory, args.trajectory_path, initial, args.initial_path);
  }
  if (!args.operating_gains_path.empty())
    options.coverage.controller = model::ReadGains(args.operating_gains_path).controller;
  options.dead_volumes = args.free_dead_volumes      ? identify::DeadVolumes::kFree
                         : args.dead_volumes == "free"  ? identify::DeadVolumes::kFree
                         : args.dead_volumes == "fixed" ? identify::DeadVolumes::kFixed
                                                        : identify::DeadVolumes::kAuto;
  options.phi_bound = args.phi_bound == "absolute" ? identify::PhiBound::kAbsolute : identify::PhiBound::kRelative;
  options.autodiff_segments = args.autodiff;
  options.flow_degree = args.flow_degree;
  options.valve_prior_rel = args.valve_prior_rel;
  SetValveLag(args.valve_lag_ms, &options);
  options.segment_length_s = args.segment_length_s;
  options.num_threads = ThreadsOrAllCores(args.threads);
  identify::IdentifyResult result = identify::Identify(logs, initial, flows, options, validation);
  result.model.provenance["inputs"].push_back(
      {{"role", "initial"}, {"name", args.initial_path},
       {"sha256", identify::Sha256OfFile(args.initial_path)}});
  result.model.provenance["command"] = "pneumo identify";

  const bool fitted = result.status == identify::IdentifyStatus::kConverged ||
                      result.status == identify::IdentifyStatus::kNotConverged ||
                      result.status == identify::IdentifyStatus::kRankDeficient;
  // The plots first (several files, and gnuplot may fail), then the model and the box together.
  std::vector<std::string> plots;
  if (fitted && !args.plot_dir.empty())
    plots = identify::WritePlots(result, logs, flows, options, args.plot_dir, validation);
  // A fit can leave a flow function wrong where no data reach (psi < 0 near supply, from logs
  // without a bench): every reader would refuse that model, so it is not written.
  if (result.ok()) {
    try {
      (void)model::ModelFromJson(model::ToJson(result.model), args.output);
    } catch (const std::exception& e) {
      std::cerr << "pneumo identify: the fitted model breaks a rule of pneumo.model/1 where the data "
                   "do not reach: " << e.what() << "; add a flow bench of that valve, or logs that "
                   "visit those pressures (no model written)\n";
      return 1;
    }
  }
  if (result.ok()) {
    model::StagedWrites outputs;
    outputs.Add(args.output, model::ToJson(result.model).dump(2) + "\n");
    if (!args.box_out.empty()) outputs.Add(args.box_out, model::ToJson(result.box).dump(2) + "\n");
    outputs.Commit();
  }

  if (args.json) {
    nlohmann::json j = identify::ResultToJson(result);
    if (result.ok()) j["model"] = args.output;
    if (result.ok() && !args.box_out.empty()) j["box_out"] = args.box_out;
    j["plots"] = plots;
    std::cout << j.dump() << "\n";
  } else if (fitted) {
    const auto& m = result.model;
    std::printf("status: %s: %s\n", identify::ToString(result.status), result.message.c_str());
    std::printf("flow degree %d (CV RMS by degree:", result.flow_degree);
    for (std::size_t d = 0; d < result.degree_cv_rms.size(); ++d)
      if (std::isfinite(result.degree_cv_rms[d])) std::printf(" %zu: %.4g", d + 1, result.degree_cv_rms[d]);
    std::printf(")\n");
    if (result.flow_degree_lowered_from != 0)
      std::printf("flow degree lowered from %d to %d: the logs do not determine the high-order flow "
                  "coefficients (%s)\n",
                  result.flow_degree_lowered_from, result.flow_degree, result.flow_degree_note.c_str());
    std::printf("solver: %d iterations, cost %.6g -> %.6g, %.2f s\n", result.iterations,
                result.initial_cost, result.final_cost, result.solve_time_s);
    for (const auto& p : result.parameters) {
      if (p.name.find("_z") != std::string::npos) continue;  // flow coefficients: see the file
      std::printf("  %-44s %12.6g  sd %.3g\n", p.name.c_str(), p.value, p.std_dev);
    }
    std::printf("model: k %.4f, b %.4g N s/m, F_dry %.4g N, V0 %.3g / %.3g m^3, mass %.4g kg\n",
                m.gas.polytropic_k, m.mechanics.viscous_N_s_per_m, m.mechanics.dry_friction_N,
                m.geometry.dead_volume_P_m3, m.geometry.dead_volume_N_m3, m.mechanics.mass_kg);
    std::printf("stiction: the carriage holds up to %.4g N while stuck, %.3g x the Coulomb level "
                "(fit.breakaway_friction_N; validation's model plant breaks loose there)\n",
                result.breakaway_ratio * m.mechanics.dry_friction_N, result.breakaway_ratio);
    if (!result.valve_prior_note.empty()) std::printf("valve prior: %s\n", result.valve_prior_note.c_str());
    if (result.valve_lag_estimated && result.valve_lag_scores.empty()) {
      std::printf("valve lag: %.3g ms, fitted with the model (sd %.2g ms", 1e3 * result.valve_lag_s,
                  1e3 * result.valve_lag_sd_s);
      if (std::isfinite(result.valve_lag_first_pass_s))
        std::printf("; the degree chosen at a first pass's %.3g ms", 1e3 * result.valve_lag_first_pass_s);
      if (!result.valve_lag_first_pass_note.empty())
        std::printf("; %s", result.valve_lag_first_pass_note.c_str());
      std::printf(")%s\n",
                  result.valve_lag_at_range_end ? "; at the fit's bound, the lag may be longer" : "");
    } else if (result.valve_lag_estimated) {
      std::printf("valve lag: %.3g ms, estimated (the logs' simulated-pressure fit by lag:",
                  1e3 * result.valve_lag_s);
      for (const auto& [lag_s, fit] : result.valve_lag_scores)
        std::printf(" %.3g ms %.2f %%", 1e3 * lag_s, fit);
      std::printf(")%s\n", result.valve_lag_at_range_end
                               ? "; at the end of the candidates' range, the lag may be longer"
                               : "");
    } else if (result.valve_lag_s > 0.0) {
      std::printf("valve lag: %.3g ms (--valve-lag-ms)\n", 1e3 * result.valve_lag_s);
    }
    if (!result.mass_prior_note.empty())
      std::printf("mass prior: %s\n", result.mass_prior_note.c_str());
    if (!result.dead_volumes_note.empty())
      std::printf("dead volumes: %s\n", result.dead_volumes_note.c_str());
    PrintFit("fit:", result.logs);
    PrintFit("validation (held out; mass by equation error):", result.validation);
    for (const auto& c : result.correlations)
      std::printf("  correlation %s ~ %s: %.3f\n", c.a.c_str(), c.b.c_str(), c.rho);
    PrintCoverage(result.coverage);
    const auto& b = result.box;
    std::printf("box: mass %.3f viscous %.3f dry %.3f phi %.3f psi %.3f (relative), phi %.3g g/s "
                "(absolute), friction rate %.4g N/s\n", b.mass_rel, b.viscous_rel, b.dry_friction_rel,
                b.phi_rel, b.psi_rel, 1e3 * b.phi_abs_kg_per_s, b.dry_friction_rate_N_per_s);
    if (result.ok()) std::printf("wrote %s%s%s\n", args.output.c_str(),
                                 args.box_out.empty() ? "" : " and ", args.box_out.c_str());
    for (const auto& p : plots) std::printf("plot %s\n", p.c_str());
  }
  if (!result.ok()) {
    std::cerr << "pneumo identify: " << identify::ToString(result.status) << ": " << result.message
              << (fitted ? " (no model written)" : "") << "\n";
    return 1;
  }
  return 0;
}


CLI::Option* AddIdentifyModelOptions(CLI::App* cmd, std::string* dead_volumes, std::string* phi_bound,
                                     std::string* valve_lag_ms) {
  CLI::Option* volumes = cmd->add_option(
      "--dead-volumes", *dead_volumes,
      "fixed: at the initial model's values; auto: estimated when the data determine them "
      "(relative sd < 10 %), else fixed, saying why; free: estimated")
      ->check(CLI::IsMember({"auto", "free", "fixed"}))
      ->capture_default_str();
  cmd->add_option("--phi-bound", *phi_bound,
                  "the box's leakage bound: relative (phi_rel, against the peak |phi|) or absolute "
                  "(phi_abs_kg_per_s: the bench's leakage error, the logs' where no bench)")
      ->check(CLI::IsMember({"relative", "absolute"}))
      ->capture_default_str();
  cmd->add_option("--valve-lag-ms", *valve_lag_ms,
                  "first-order lag of the valves' spools [ms] that u goes through before the "
                  "static flow functions; auto: estimated from the logs by a scan of fits (0-6.5 "
                  "ms); fit: fitted with the model, one parameter more (0-20 ms)")
      ->capture_default_str();
  return volumes;
}

Command AddIdentifyCommand(CLI::App* app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app->add_subcommand(
      "identify",
      "Fit the actuator model (eq. 1-4) to rig logs: equation error, then multiple-shooting\n"
      "output error in Ceres. Exits 1 when the fit fails (no excitation, not converged, rank\n"
      "deficient). Example:\n  pneumo identify data/logs/tracking_17kg.csv data/logs/tracking_27kg.csv "
      "--initial data/nominal_model.json -o model.json");
  cmd->add_option("logs", args->logs, "pneumo.log/1 files (one mass each)")
      ->required()
      ->check(CLI::ExistingFile)->default_str("");
  cmd->add_option("--initial", args->initial_path,
                  "pneumo.model/1: geometry, r, T, supply/exhaust taken as measured; the rest "
                  "are first guesses")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--flow", args->flows, "pneumo.flow/1 flow-bench files (metadata 'valve: P|N')")
      ->check(CLI::ExistingFile)->default_str("");
  cmd->add_option("--validate-on", args->validate_on, "held-out pneumo.log/1 files")
      ->check(CLI::ExistingFile)->default_str("");
  CLI::Option* volumes =
      AddIdentifyModelOptions(cmd, &args->dead_volumes, &args->phi_bound, &args->valve_lag_ms);
  cmd->add_option("--valve-prior", args->valve_prior_rel,
                  "with one valve benched: the other chamber's flows tied to its bench within this "
                  "relative difference (valves of one type), e.g. 0.05; 0: from the logs alone")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--free-dead-volumes", args->free_dead_volumes, "the same as --dead-volumes free")
      ->excludes(volumes);
  cmd->add_flag("--autodiff", args->autodiff,
                "segment Jacobians by Ceres autodiff (the reference) instead of the analytic sensitivities");
  cmd->add_option("--box-out", args->box_out, "write a data-derived pneumo.box/1");
  cmd->add_option("--plot", args->plot_dir, "write figures (gnuplot, PNG and SVG) into this directory");
  cmd->add_flag("--json", args->json, "print the result as one JSON object");
  cmd->add_option("--flow-degree", args->flow_degree,
                  "degree of the flow polynomials (default 0: chosen by cross-validation)")
      ->check(CLI::Range(0, 5));
  // A segment spans a few samples at least and a log at most (its count is duration / length).
  cmd->add_option("--segment-length", args->segment_length_s, "multiple-shooting segment [s], 0.01 to 100")
      ->check(FiniteRange(0.01, 100.0));
  cmd->add_option("--threads", args->threads,
                  "solver threads (0: all cores; the fit differs in its last digits with the count)")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--trajectory", args->trajectory_path,
                  "pneumo.trajectory/1 the gains will track, for the coverage report (default: the paper's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--operating-gains", args->operating_gains_path,
                  "pneumo.gains/1 whose law tracks --trajectory in the coverage's closed loop "
                  "(default: data/gains_hand_tuned.json's settings)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-coverage", args->no_coverage,
                "no coverage report and no box widening where the data do not cover the operating trajectory");
  cmd->add_option("-o,--output", args->output, "the identified pneumo.model/1")->required();
  return {cmd, [args] { return RunIdentify(*args); }};
}

}  // namespace pneumo::apps
