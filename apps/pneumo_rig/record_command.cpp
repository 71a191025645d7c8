// `pneumo-rig record`: a closed-loop experiment on the virtual bench, written as pneumo.log/1.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli_checks.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig_cli {
namespace {

struct RecordArgs {
  std::string experiment{"tracking"};
  std::string rig_path;
  std::string output_path;
  double duration_s{30.0};
  double prbs_amplitude_V{1.5};
  double dither_V{0.3};  // holds
  double hold_ms{40.0};  // holds
  double chirp_s{0.0};
  double chirp_amplitude_m{rig::TrackingExperimentOptions{}.chirp_amplitude_m};
  double mass_kg{0.0};  // 0: the rig file's mass
  double kp_V_per_m{rig::TrackingExperimentOptions{}.kp_V_per_m};
  double kd_V_s_per_m{rig::TrackingExperimentOptions{}.kd_V_s_per_m};
  std::uint64_t seed{1};
};

void RunRecord(const RecordArgs& args) {
  if (!(args.chirp_s < args.duration_s))
    throw CLI::ValidationError("--chirp-s", "the chirp (" + std::to_string(args.chirp_s) +
                                                " s) must be shorter than --duration (" +
                                                std::to_string(args.duration_s) + " s)");
  rig::RigParams params =
      args.rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(args.rig_path);
  // -o must not be the --rig file it reads (pneumo's CheckOutputsApart, for the one input here).
  apps::CheckNotTheInput("-o", args.output_path, "--rig", args.rig_path);
  model::CheckWritable(args.output_path);  // before the experiment, not after
  if (args.mass_kg > 0.0) params.mass_kg = args.mass_kg;
  rig::TrackingExperimentOptions options =
      args.experiment == "holds"
          ? rig::HoldsExperiment(args.duration_s, args.dither_V, 1e-3 * args.hold_ms,
                                 params.sample_time_s, args.seed)
          : rig::TrackingExperimentOptions{};
  options.duration_s = args.duration_s;
  if (args.experiment == "tracking") options.prbs_amplitude_V = args.prbs_amplitude_V;
  options.kp_V_per_m = args.kp_V_per_m;
  options.kd_V_s_per_m = args.kd_V_s_per_m;
  options.seed = args.seed;
  options.chirp_s = args.chirp_s;
  options.chirp_amplitude_m = args.chirp_amplitude_m;
  const model::RigLog log = rig::RecordTrackingExperiment(params, options);
  model::WriteLog(args.output_path, log);

  const auto [p_P_lo, p_P_hi] = std::minmax_element(log.p_P_Pa.begin(), log.p_P_Pa.end());
  const auto [p_N_lo, p_N_hi] = std::minmax_element(log.p_N_Pa.begin(), log.p_N_Pa.end());
  const auto [y_lo, y_hi] = std::minmax_element(log.y_m.begin(), log.y_m.end());
  std::size_t end_stop = 0;
  for (const auto& [key, value] : log.metadata)
    if (key == "end_stop_samples") end_stop = std::stoul(value);
  std::printf(
      "pneumo-rig: wrote %zu samples (%g s, mass %g kg, seed %llu) to %s: p_P in [%.2f, %.2f] "
      "bar, p_N in [%.2f, %.2f] bar, y in [%.4f, %.4f] m, end stop touched in %zu samples\n",
      log.size(),
      args.duration_s,
      params.mass_kg,
      static_cast<unsigned long long>(args.seed),
      args.output_path.c_str(),
      *p_P_lo / 1e5,
      *p_P_hi / 1e5,
      *p_N_lo / 1e5,
      *p_N_hi / 1e5,
      *y_lo,
      *y_hi,
      end_stop);
}

}  // namespace

void AddRecordCommand(CLI::App* app) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* sub = app->add_subcommand(
      "record",
      "Run a closed-loop experiment on the virtual bench and write a pneumo.log/1 CSV.\n"
      "tracking: u = sat(kp (y_ref - y) - kd v + PRBS) following random quintic moves within\n"
      "+-0.2 m (durations 0.4-2 s, holds 0.2-1 s), all drawn from the seed; 4 ms samples.\n"
      "holds: the same loop with a random-level dither (uniform in +-dither-V, held hold-ms)\n"
      "instead of the PRBS and holds of 1-3 s: it visits the near-null valve flow that\n"
      "`pneumo identify` reports uncovered.");
  sub->add_option("--experiment", args->experiment, "Experiment to run: tracking or holds")
      ->check(CLI::IsMember({"tracking", "holds"}))
      ->capture_default_str();
  // At most a day: the log is held in memory (21.6 million samples at 4 ms).
  sub->add_option("--duration", args->duration_s, "Duration [s], up to a day")
      ->check(apps::Positive())
      ->check(apps::FiniteRange(0.0, 86400.0))
      ->capture_default_str();
  sub->add_option("--prbs-amplitude", args->prbs_amplitude_V, "PRBS amplitude added to u [V]")
      ->check(apps::FiniteRange(0.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--dither-V", args->dither_V, "holds: random-level dither amplitude [V]")
      ->check(apps::FiniteRange(0.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--hold-ms", args->hold_ms, "holds: how long each dither level is held [ms]")
      ->check(apps::Positive())
      ->check(apps::FiniteRange(0.0, 1e6))
      ->capture_default_str();
  sub->add_option("--chirp-s", args->chirp_s,
                  "End with this many seconds of a 0.2-3 Hz chirp about the last position [s]")
      ->check(apps::FiniteRange(0.0, 86400.0))
      ->capture_default_str();
  sub->add_option("--chirp-amplitude", args->chirp_amplitude_m, "Chirp amplitude [m]")
      ->check(apps::FiniteRange(0.0, 10.0))
      ->capture_default_str();
  sub->add_option("--mass", args->mass_kg, "Moving mass [kg] (default: the rig file's, 27)")
      ->check(apps::Positive())
      ->check(apps::FiniteRange(0.0, 1e4));
  sub->add_option("--kp", args->kp_V_per_m, "Position gain [V/m]")
      ->check(apps::FiniteRange(-1e6, 1e6))
      ->capture_default_str();
  sub->add_option("--kd", args->kd_V_s_per_m, "Velocity gain [V s/m]")
      ->check(apps::FiniteRange(-1e6, 1e6))
      ->capture_default_str();
  sub->add_option("--rig", args->rig_path, "Rig parameters, pneumo.rig/1 JSON (default: built-in)")
      ->check(CLI::ExistingFile);
  sub->add_option("--seed", args->seed, "Seed of the reference, PRBS and sensor noise")
      ->check(apps::NotNegative())
      ->capture_default_str();
  sub->add_option("-o,--output", args->output_path, "Output log (pneumo.log/1 CSV)")->required();
  sub->footer(
      "Example:\n"
      "  pneumo-rig record --experiment tracking --mass 17 --duration 20 --seed 2 \\\n"
      "      -o data/logs/tracking_17kg.csv\n"
      "  pneumo-rig record --experiment holds --dither-V 0.3 --hold-ms 40 --duration 60 -o holds.csv\n"
      "  pneumo-rig record --experiment holds --dither-V 0.5 --duration 30 --chirp-s 10 \\\n"
      "      --chirp-amplitude 0.04 -o held_out.csv");
  sub->callback([args] { RunRecord(*args); });
}

}  // namespace pneumo::rig_cli
