// pneumo identify on one 60 s virtual-rig log at 4 ms (15 000 samples) with the flow bench of
// both valves: equation error, degree selection, the multiple-shooting output-error fit,
// covariance and fit figures. Target (issue 3): under 2 s wall on the CI machine (measured
// 0.67 s on two threads of the 2-core machine).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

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

// Issue 12's case: a 32/20 mm cylinder of 0.5 m stroke at 7 bar, two 60 s logs (P control and
// PRBS dither, 17 and 27 kg) and the flow bench of valve P only, flow degree chosen by
// cross-validation. Target: under 2 s on 2 cores (8.4 s of solver time when filed; 1.48-1.80 s).
void BM_IdentifyTwoLogsOneBenchedValve(benchmark::State& state) {
  rig::RigParams params = rig::DefaultRigParams();
  params.geometry.area_P_m2 = M_PI * 0.016 * 0.016;
  params.geometry.area_N_m2 = M_PI * (0.016 * 0.016 - 0.010 * 0.010);
  params.geometry.stroke_m = 0.5;
  params.sensors.position_span_m = 0.5;
  params.supply_pressure_Pa = 7.0e5;
  std::vector<identify::NamedLog> logs;
  for (const double mass_kg : {17.0, 27.0}) {
    params.mass_kg = mass_kg;
    rig::TrackingExperimentOptions o;
    o.duration_s = 60.0;
    o.seed = mass_kg == 17.0 ? 11 : 12;
    logs.push_back({"rig_60s_" + std::to_string(static_cast<int>(mass_kg)) + "kg",
                    rig::RecordTrackingExperiment(params, o), ""});
  }
  const std::vector<identify::NamedFlow> flows = {
      {"bench_P", rig::RecordFlowBench(params, rig::Chamber::kP, rig::FlowBenchOptions{}),
       identify::FlowChamber::kP, ""}};
  const model::Model initial = rig::NominalModelOf(params);
  identify::IdentifyOptions options;
  options.num_threads = static_cast<int>(state.range(0));
  // Arg 1: the valves' lag fitted with the model (--valve-lag-ms fit; the rig's spools: 2 ms).
  if (state.range(1) == 1) {
    options.estimate_valve_lag = true;
    options.valve_lag_estimate = identify::ValveLagEstimate::kJoint;
  }
  identify::IdentifyResult r;
  for (auto _ : state) {
    r = identify::Identify(logs, initial, flows, options);
    benchmark::DoNotOptimize(r.final_cost);
  }
  state.counters["samples"] = static_cast<double>(logs[0].log.size() + logs[1].log.size());
  state.counters["solver_iterations"] = r.iterations;
  state.counters["solve_s"] = r.solve_time_s;
  state.counters["flow_degree"] = r.flow_degree;
  state.counters["ok"] = r.ok() ? 1.0 : 0.0;
  state.counters["valve_lag_ms"] = 1e3 * r.valve_lag_s;
}
BENCHMARK(BM_IdentifyTwoLogsOneBenchedValve)
    ->ArgNames({"threads", "fit_lag"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

// As `pneumo identify` runs it: freed solver memory kept for the next solve (KeepSolverMemory).
int main(int argc, char** argv) {
  pneumo::identify::KeepSolverMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
