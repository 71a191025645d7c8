// pneumo identify on one 60 s virtual-rig log at 4 ms (15 000 samples) with the flow bench of
// both valves: equation error, degree selection, the multiple-shooting output-error fit,
// covariance and fit figures. Target (issue 3): under 2 s wall on the CI machine (measured
// 1.2 s on two threads of the 2-core machine).
#include <benchmark/benchmark.h>

#include "pneumo/identify/identify.hpp"
#include "pneumo/rig/experiments.hpp"

namespace {

using namespace pneumo;

void BM_IdentifySixtySecondLog(benchmark::State& state) {
  rig::RigParams params = rig::DefaultRigParams();
  rig::TrackingExperimentOptions o;
  o.duration_s = 60.0;
  o.seed = 5;
  const std::vector<identify::NamedLog> logs = {
      {"rig_60s", rig::RecordTrackingExperiment(params, o), ""}};
  std::vector<identify::NamedFlow> flows;
  for (const rig::Chamber c : {rig::Chamber::kP, rig::Chamber::kN})
    flows.push_back({"bench", rig::RecordFlowBench(params, c, rig::FlowBenchOptions{}),
                     c == rig::Chamber::kP ? identify::FlowChamber::kP
                                           : identify::FlowChamber::kN,
                     ""});
  const model::Model initial = rig::NominalModelOf(params);
  identify::IdentifyOptions options;
  options.num_threads = static_cast<int>(state.range(0));
  int iterations = 0;
  bool ok = true;
  for (auto _ : state) {
    const identify::IdentifyResult r = identify::Identify(logs, initial, flows, options);
    benchmark::DoNotOptimize(r.final_cost);
    iterations = r.iterations;
    ok = ok && r.ok();
  }
  state.counters["samples"] = static_cast<double>(logs[0].log.size());
  state.counters["solver_iterations"] = iterations;
  state.counters["ok"] = ok ? 1.0 : 0.0;
}
BENCHMARK(BM_IdentifySixtySecondLog)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
