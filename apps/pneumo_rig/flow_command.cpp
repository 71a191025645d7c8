// `pneumo-rig flow`: the static flow-bench sweep of one valve, written as pneumo.flow/1.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "cli_checks.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/flow_io.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig_cli {
namespace {

struct FlowArgs {
  std::string valve{"P"};
  std::string rig_path;
  std::string output_path;
  std::uint64_t seed{1};
};

void RunFlow(const FlowArgs& args) {
  const rig::RigParams params =
      args.rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(args.rig_path);
  // -o must not be the --rig file it reads (pneumo's CheckOutputsApart, for the one input here).
  apps::CheckNotTheInput("-o", args.output_path, "--rig", args.rig_path);
  model::CheckWritable(args.output_path);
  rig::FlowBenchOptions options;
  options.seed = args.seed;
  const rig::Chamber chamber = args.valve == "P" ? rig::Chamber::kP : rig::Chamber::kN;
  const model::FlowMeasurements flow = rig::RecordFlowBench(params, chamber, options);
  model::WriteFlow(args.output_path, flow);

  const auto [p_lo, p_hi] = std::minmax_element(flow.p_Pa.begin(), flow.p_Pa.end());
  const auto [q_lo, q_hi] = std::minmax_element(flow.qm_kg_per_s.begin(), flow.qm_kg_per_s.end());
  std::printf(
      "pneumo-rig: wrote %zu points (valve %s, %d inputs x %d pressures, seed %llu) to %s: "
      "p in [%.2f, %.2f] bar, qm in [%.3f, %.3f] g/s\n",
      flow.size(),
      args.valve.c_str(),
      options.input_count,
      options.pressure_count,
      static_cast<unsigned long long>(args.seed),
      args.output_path.c_str(),
      *p_lo / 1e5,
      *p_hi / 1e5,
      *q_lo * 1e3,
      *q_hi * 1e3);
}

}  // namespace

void AddFlowCommand(CLI::App* app) {
  auto args = std::make_shared<FlowArgs>();
  CLI::App* sub = app->add_subcommand(
      "flow",
      "Measure one valve's static characteristic on a virtual flow bench: u in [-10, 10] V\n"
      "(21 values) x p in [1.1, 6.9] bar (13 values), spool settled, 0.5 % multiplicative\n"
      "noise; writes a pneumo.flow/1 CSV whose u column is the valve's own input w\n"
      "(w = u for P, w = -u for N). Positive qm enters the chamber.");
  sub->add_option("--valve", args->valve, "Which valve: P or N")
      ->check(CLI::IsMember({"P", "N"}))
      ->capture_default_str();
  sub->add_option("--rig", args->rig_path, "Rig parameters, pneumo.rig/1 JSON (default: built-in)")
      ->check(CLI::ExistingFile);
  sub->add_option("--seed", args->seed, "Seed of the measurement noise")
      ->check(apps::NotNegative())
      ->capture_default_str();
  sub->add_option("-o,--output", args->output_path, "Output file (pneumo.flow/1 CSV)")->required();
  sub->footer("Example:\n  pneumo-rig flow --valve N --seed 1 -o data/flow_bench_N.csv");
  sub->callback([args] { RunFlow(*args); });
}

}  // namespace pneumo::rig_cli
