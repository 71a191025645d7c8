// `pneumo-run`: the controller that drives a bench with a gains file, writes the run as
// pneumo.log/1 and prints the loop's statistics and the tracking metrics.
// Exit codes: 0 completed, 3 safety stop, 130 interrupted (Ctrl-C), 2 a user error (bad flag,
// refused gains file, bench not answering).
#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli_checks.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/signature.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/rig/rig_params.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/runtime/in_process_bench.hpp"
#include "pneumo/runtime/realtime.hpp"
#include "pneumo/runtime/session.hpp"
#include "pneumo/runtime/trajectory_choice.hpp"
#include "pneumo/runtime/udp_bench.hpp"

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSigint(int) { g_interrupted.store(true); }

// Every signal that ends a session from a terminal or a supervisor (a closed ssh session sends
// SIGHUP) brakes and stops the bench; none may kill the process with the valves open.
void StopOnSignals() {
  struct sigaction action {};
  action.sa_handler = OnSigint;
  action.sa_flags = SA_RESTART;  // the run's last prints are not cut short by a second signal
  sigemptyset(&action.sa_mask);
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT})
    ::sigaction(signal_number, &action, nullptr);
}

struct Args {
  std::string gains_path;
  std::string bench{"sim"};
  std::string trajectory_path;
  std::string log_path;
  std::string rig_path;
  std::uint64_t seed{1};
  double mass_kg{0.0};  // 0: --bench sim's rig mass, or unknown on a real bench
  bool rt{false};
  int rt_priority{80};
  int cpu{-1};
  bool no_brake{false};
  bool sim_real_time{false};
  bool allow_unverified{false};
  bool allow_other_trajectory{false};
  std::string require_signature;  // a pneumo.public_key/1 file: run only gains it signed
};

int Run(const Args& args) {
  using namespace pneumo;
  // Before the bench moves: a log that cannot be written would lose the whole run.
  if (!args.log_path.empty()) {
    try {
      model::CheckWritable(args.log_path);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("--log: ") + e.what() + " (nothing was sent to the bench)");
    }
  }
  // Before the gains are even looked at: signed by the key the operator trusts, or nothing runs.
  if (!args.require_signature.empty()) {
    const model::PublicKey key = model::ReadPublicKey(args.require_signature);
    const model::SignatureCheck check =
        model::VerifySignature(model::ReadJsonFile(args.gains_path), args.gains_path, key);
    if (!check.good)
      throw std::runtime_error("--require-signature " + args.require_signature + ": " + check.message +
                               " (nothing was sent to the bench)");
    std::printf("pneumo-run: %s\n", check.message.c_str());
  }
  const model::Gains gains = model::ReadGains(args.gains_path);
  std::optional<model::Trajectory> given;
  if (!args.trajectory_path.empty()) given = model::ReadTrajectory(args.trajectory_path);
  const runtime::TrajectoryChoice choice = runtime::ChooseTrajectory(
      gains, args.gains_path, given, args.trajectory_path, args.allow_other_trajectory);
  const model::Trajectory& trajectory = choice.trajectory;
  // Before the bench moves: a reference beyond the stroke would drive the carriage into a stop.
  model::CheckWithinStroke(trajectory,
                           args.trajectory_path.empty() ? args.gains_path + " (its trajectory)"
                                                        : args.trajectory_path,
                           gains.model.geometry.stroke_m, "the stroke of " + args.gains_path + "'s model");
  std::string trajectory_note;
  if (choice.source == "validated") {
    trajectory_note = "the one the gains were validated on (" + args.gains_path +
                      " /validation/trajectory)";
  } else if (choice.source == "other") {
    trajectory_note = args.trajectory_path +
                      ", not the one the gains were validated on (--allow-other-trajectory)";
  } else if (choice.source == "given") {
    trajectory_note = args.trajectory_path;
  } else {
    trajectory_note = "the paper's (the gains name none)";
  }
  std::printf("pneumo-run: trajectory: %s\n", trajectory_note.c_str());

  std::unique_ptr<rig::VirtualRig> plant;
  std::unique_ptr<runtime::Bench> bench;
  double sim_mass_kg = 0.0;
  if (args.bench == "sim") {
    rig::RigParams params =
        args.rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(args.rig_path);
    if (args.mass_kg > 0.0) params.mass_kg = args.mass_kg;  // put on the virtual carriage
    sim_mass_kg = params.mass_kg;
    plant = std::make_unique<rig::VirtualRig>(params, rig::VirtualRigOptions{.seed = args.seed});
    bench = std::make_unique<runtime::InProcessBench>(
        plant.get(),
        runtime::InProcessBenchOptions{
            .sample_time_s = params.sample_time_s,
            .initial_position_m = trajectory.initial_position_m(),
            .clock = args.sim_real_time ? runtime::Clock::kRealTime : runtime::Clock::kSimulated});
  } else {
    bench = std::make_unique<runtime::UdpBench>(runtime::ParseUdpUrl(args.bench));
  }
  const runtime::RealtimeGrant realtime = runtime::RequestRealtime(
      {.fifo_priority = args.rt ? args.rt_priority : 0, .lock_memory = args.rt, .cpu = args.cpu});
  StopOnSignals();
  std::printf("pneumo-run: real time: %s\n", realtime.text.c_str());
  std::fflush(stdout);  // from here on a signal stops the bench (a test waits for this line)

  runtime::SessionOptions options;
  options.gate.allow_unverified = args.allow_unverified;
  options.controller.brake.enabled = !args.no_brake;
  options.controller.metadata.emplace_back("trajectory", trajectory_note);
  options.controller.metadata.emplace_back("realtime", realtime.text);
  options.controller.carriage_mass_kg = args.mass_kg > 0.0 ? args.mass_kg : sim_mass_kg;
  runtime::RunReport r;
  try {
    r = runtime::RunSession(bench.get(), gains, args.gains_path, trajectory, options,
                            &g_interrupted);
  } catch (const runtime::StartInterrupted& e) {
    std::fprintf(stderr, "pneumo-run: %s\n", e.what());
    return 130;
  }
  if (!r.proof.empty()) std::printf("pneumo-run: %s\n", r.proof.c_str());
  for (const std::string& w : r.waived)
    std::printf("pneumo-run: unverified gains (--allow-unverified): %s\n", w.c_str());

  const runtime::LoopStats& s = r.stats;
  const runtime::TrackingMetrics& m = r.metrics;
  std::printf("pneumo-run: %s on %s: %zu samples (twisting alpha_m %g, alpha_M %g, lambda %g /s, "
              "Ts %g s)\n",
              r.StopMessage().c_str(), bench->description(), s.samples, gains.controller.alpha_m,
              gains.controller.alpha_M, gains.controller.lambda_per_s,
              gains.controller.sample_time_s);
  std::printf("  loop: period jitter p50 %.1f us, p99 %.1f us, max %.1f us; compute per step p50 "
              "%.1f us, p99 %.1f us, max %.1f us\n",
              s.jitter_us.p50, s.jitter_us.p99, s.jitter_us.max, s.compute_us.p50,
              s.compute_us.p99, s.compute_us.max);
  std::printf("        late %zu, missed %zu, periods without a sample %zu; dropped datagrams %llu "
              "(wrong size %llu, wrong magic %llu, non-finite %llu, old seq %llu), send failures "
              "%llu\n",
              s.late, s.missed, s.timeouts, static_cast<unsigned long long>(s.bench.dropped()),
              static_cast<unsigned long long>(s.bench.wrong_size),
              static_cast<unsigned long long>(s.bench.wrong_magic),
              static_cast<unsigned long long>(s.bench.non_finite),
              static_cast<unsigned long long>(s.bench.old_seq),
              static_cast<unsigned long long>(s.bench.send_failed));
  std::printf("        command lag (seq - 1 - applied_seq): %s\n", s.CommandLagText().c_str());
  if (s.bench.other_sender > 0)
    std::printf("        %llu datagrams came from another host than the bench's (dropped)\n",
                static_cast<unsigned long long>(s.bench.other_sender));
  if (s.stop_resends > 0)
    std::printf("        the bench sent %zu measurements after the stop: each was answered by "
                "another stop\n", s.stop_resends);
  const std::string until =
      r.brake.end == runtime::BrakeEnd::kNone ? "" : ", until the stop (braking not counted)";
  std::printf("  tracking (measured y%s): max |e| %.3f mm (during moves %.3f mm), RMS %.3f mm, "
              "steady state %.1f um\n",
              until.c_str(), m.max_error_m * 1e3, m.max_error_moves_m * 1e3, m.rms_error_m * 1e3,
              m.steady_state_error_m * 1e6);
  if (!args.log_path.empty()) {
    if (r.log.size() == 0) {
      std::printf("  log: no sample to write\n");
    } else {
      model::WriteLog(args.log_path, r.log);
      std::printf("  log: %s (%zu samples)\n", args.log_path.c_str(), r.log.size());
    }
  }
  std::fflush(stdout);
  switch (r.stop) {
    case runtime::StopKind::kCompleted: return 0;
    case runtime::StopKind::kInterrupted:
      std::fprintf(stderr, "pneumo-run: %s\n", r.StopMessage().c_str());
      return 130;
    case runtime::StopKind::kTripped:
      std::fprintf(stderr, "pneumo-run: %s\n", r.StopMessage().c_str());
      return 3;
  }
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  // Until the session installs its stop handlers: a kill while a file is written leaves no
  // temporary file (afterwards a signal only stops the run, and the log is written whole).
  pneumo::model::RemoveTemporaryFilesOnSignals();
  CLI::App app{"pneumo-run " PNEUMO_VERSION
               ": drives a bench with a pneumo.gains/1 file. Runs the trajectory, writes the\n"
               "run as pneumo.log/1 and prints the loop's statistics and the tracking metrics.\n"
               "Exit codes: 0 completed, 3 safety stop, 130 Ctrl-C, 2 user error."};
  app.set_version_flag("--version", std::string(PNEUMO_VERSION));
  Args args;
  app.add_option("gains", args.gains_path, "Gains file (pneumo.gains/1)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--bench", args.bench,
                 "udp://HOST:PORT (pneumo.bench/1, e.g. pneumo-rig serve) or sim (the virtual rig "
                 "in this process)")
      ->required();
  app.add_option("--trajectory", args.trajectory_path,
                 "Reference (pneumo.trajectory/1; default: the one the gains were validated on, "
                 "else the paper's)")
      ->check(CLI::ExistingFile);
  app.add_flag("--allow-other-trajectory", args.allow_other_trajectory,
               "Run a --trajectory that differs from the gains' validated one (the validation "
               "does not cover it); written in the log");
  app.add_option("--log", args.log_path, "Write the run here (pneumo.log/1 CSV)");
  app.add_option("--rig", args.rig_path, "--bench sim: rig parameters (pneumo.rig/1)")
      ->check(CLI::ExistingFile);
  app.add_option("--mass-kg", args.mass_kg,
                 "The mass on the carriage, written in the log as mass_kg (identify's prior); with "
                 "--bench sim also the virtual rig's (default: the rig's); on a real bench, "
                 "without it the gains' nominal mass is written, and said so in the log")
      ->check(pneumo::apps::Positive());
  app.add_option("--seed", args.seed, "--bench sim: sensor noise seed")
      ->check(pneumo::apps::NotNegative())
      ->capture_default_str();
  app.add_flag("--sim-real-time", args.sim_real_time,
               "--bench sim: pace the virtual rig at the sample time (default: simulated time)");
  app.add_flag("--rt", args.rt,
               "Ask for SCHED_FIFO (--rt-priority) and locked memory for the loop; says which "
               "were granted, here and in the log");
  app.add_option("--rt-priority", args.rt_priority, "SCHED_FIFO priority with --rt")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  app.add_option("--cpu", args.cpu, "Pin the loop's thread to this CPU (default: anywhere)")
      ->check(CLI::Range(0, 1023));
  app.add_flag("--no-brake", args.no_brake,
               "After a trip, close the valves at once instead of braking to rest first (see "
               "README, Safety)");
  app.add_flag("--allow-unverified", args.allow_unverified,
               "Run gains without a holding certificate or a passed validation (hand-tuned); "
               "written in the log as 'unverified: true'");
  app.add_option("--require-signature", args.require_signature,
                 "Run only gains signed by this key (pneumo.public_key/1, from pneumo keygen; "
                 "pneumo sign signs)")
      ->check(CLI::ExistingFile);
  app.footer(
      "Examples:\n"
      "  pneumo-run out/pipeline/gains.json --bench sim --log run.csv\n"
      "  pneumo-rig serve --port 5555 &\n"
      "  pneumo-run out/pipeline/gains.json --bench udp://127.0.0.1:5555 --rt --log run.csv");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "pneumo-run: " << e.what() << " (see pneumo-run --help)\n";
    return 2;
  }
  try {
    return Run(args);
  } catch (const std::exception& e) {
    std::cerr << "pneumo-run: " << e.what() << "\n";
    return 2;
  }
}
