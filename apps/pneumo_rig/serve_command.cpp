// `pneumo-rig serve`: the virtual rig as a real-time pneumo.bench/1 bench over UDP.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "cli_checks.hpp"
#include "pneumo/rig/bench_server.hpp"
#include "pneumo/rig/rig_params.hpp"
#include "pneumo/runtime/realtime.hpp"

namespace pneumo::rig_cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int) { g_interrupted.store(true); }

struct ServeArgs {
  std::string host{"127.0.0.1"};
  int port{5555};
  std::string rig_path;
  bool rt{false};
  int rt_priority{80};
  int cpu{-1};
  rig::BenchServerOptions options;
};

void RunServe(ServeArgs* args) {
  const rig::RigParams params =
      args->rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(args->rig_path);
  if (std::abs(args->options.initial_position_m) > params.upper_stop_m()) {
    char text[160];
    std::snprintf(text, sizeof text, "--initial-position: %g m is outside the rig's end stops, +-%g m",
                  args->options.initial_position_m, params.upper_stop_m());
    throw std::runtime_error(text);
  }
  args->options.host = args->host;
  args->options.port = static_cast<std::uint16_t>(args->port);
  rig::BenchServer server(params, args->options);
  const runtime::RealtimeGrant realtime = runtime::RequestRealtime(
      {.fifo_priority = args->rt ? args->rt_priority : 0, .lock_memory = args->rt, .cpu = args->cpu});
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  // The first line is read by scripts and tests (the port, when --port 0 chose one).
  std::printf("pneumo-rig serve: listening on udp://%s:%u (sample time %g s, watchdog %d samples)\n",
              args->host.c_str(), static_cast<unsigned>(server.port()), params.sample_time_s,
              args->options.watchdog_samples);
  std::printf("pneumo-rig serve: real time: %s\n", realtime.text.c_str());
  std::fflush(stdout);
  const rig::BenchServerResult r = server.Run(&g_interrupted);
  std::printf(
      "pneumo-rig serve: %s; %llu samples sent, %llu commands applied, dropped: %llu wrong size, "
      "%llu wrong magic, %llu non-finite, %llu old seq; watchdog held u = 0 for %llu samples; "
      "injected: %llu drops, %llu delays\n",
      r.end.c_str(), static_cast<unsigned long long>(r.samples_sent),
      static_cast<unsigned long long>(r.commands_applied),
      static_cast<unsigned long long>(r.dropped_wrong_size),
      static_cast<unsigned long long>(r.dropped_wrong_magic),
      static_cast<unsigned long long>(r.dropped_non_finite),
      static_cast<unsigned long long>(r.dropped_old_seq),
      static_cast<unsigned long long>(r.watchdog_samples),
      static_cast<unsigned long long>(r.injected_drops),
      static_cast<unsigned long long>(r.injected_delays));
}

}  // namespace

void AddServeCommand(CLI::App* app) {
  auto args = std::make_shared<ServeArgs>();
  rig::BenchServerOptions& o = args->options;
  CLI::App* sub = app->add_subcommand(
      "serve",
      "Serve the virtual rig as a pneumo.bench/1 bench over UDP: the clock master, in real time\n"
      "at the rig's sample time, with the watchdog of formats.md (u = 0 after 3 samples without\n"
      "a command). Waits for a controller's first command, serves one session, then exits.");
  sub->add_option("--host", args->host, "Address to bind (numeric IPv4)")->capture_default_str();
  sub->add_option("--port", args->port, "UDP port (0: an ephemeral one, printed on the first line)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  sub->add_option("--rig", args->rig_path, "Rig parameters, pneumo.rig/1 JSON (default: built-in)")
      ->check(CLI::ExistingFile);
  sub->add_option("--seed", o.seed, "Seed of the sensor noise and the fault draws")
      ->check(apps::NotNegative())
      ->capture_default_str();
  sub->add_option("--duration", o.duration_s, "Session length [s] (0: until the controller stops), up to a day")
      ->check(apps::FiniteRange(0.0, 86400.0))
      ->capture_default_str();
  sub->add_option("--connect-timeout", o.connect_timeout_s,
                  "Give up when no controller connects within this [s] (0: wait forever)")
      ->check(apps::FiniteRange(0.0, 86400.0))
      ->capture_default_str();
  sub->add_option("--initial-position", o.initial_position_m, "Carriage position at start [m] (within the rig's end stops)")
      ->check(apps::FiniteRange(-5.0, 5.0))
      ->capture_default_str();
  sub->add_option("--watchdog", o.watchdog_samples, "Samples without a command before u = 0")
      ->check(apps::NotNegative())
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_flag("--rt", args->rt,
                "Ask for SCHED_FIFO (--rt-priority) and locked memory; says which were granted");
  sub->add_option("--rt-priority", args->rt_priority, "SCHED_FIFO priority with --rt")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  sub->add_option("--cpu", args->cpu, "Pin the serving thread to this CPU (default: anywhere)")
      ->check(CLI::Range(0, 1023));
  auto* faults = sub->add_option_group("Fault injection");
  faults->add_option("--drop-fraction", o.faults.drop_fraction,
                     "Drop this fraction of datagrams, each way")
      ->check(apps::FiniteRange(0.0, 1.0));
  faults->add_option("--delay-fraction", o.faults.delay_fraction,
                     "Send this fraction of measurements --delay-ms late")
      ->check(apps::FiniteRange(0.0, 1.0));
  faults->add_option("--delay-ms", o.faults.delay_ms, "Delay of the delayed measurements [ms], up to 10 s")
      ->check(apps::FiniteRange(0.0, 10000.0));
  // Sequence numbers are uint32 (formats.md).
  faults->add_option("--nan-after", o.faults.nan_after, "From this seq on, send p_P = NaN")
      ->check(apps::NotNegative())->check(CLI::Range(0L, 4294967295L));
  faults->add_option("--freeze-after", o.faults.freeze_after,
                     "From this seq on, repeat the sensors' previous values")
      ->check(apps::NotNegative())->check(CLI::Range(0L, 4294967295L));
  faults->add_option("--stop-after", o.faults.stop_after, "Go silent after sending this seq")
      ->check(apps::NotNegative())->check(CLI::Range(0L, 4294967295L));
  sub->footer(
      "Example:\n"
      "  pneumo-rig serve --port 5555 --seed 3 &\n"
      "  pneumo-run gains.json --bench udp://127.0.0.1:5555 --log run.csv");
  sub->callback([args] { RunServe(args.get()); });
}

}  // namespace pneumo::rig_cli
