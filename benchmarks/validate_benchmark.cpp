// Monte Carlo throughput: 10 000 runs of the paper's trajectory (1 nominal + 128 corners + 9871
// Latin hypercube samples of Table I) on the nominal-model plant at its tested accuracy (1 ms
// RK4 between 4 ms samples), noisy sensors, on two threads. Target: >= 400 runs/s in total.
#include <benchmark/benchmark.h>

#include "pneumo/model/json_io.hpp"
#include "pneumo/validate/monte_carlo.hpp"

namespace {

void BM_MonteCarlo10000PaperRuns(benchmark::State& state) {
  pneumo::validate::Scenario scenario;
  scenario.gains = pneumo::model::ReadGains(PNEUMO_SOURCE_DIR "/data/gains_hand_tuned.json");
  scenario.trajectory = pneumo::model::PaperTrajectory(scenario.gains.model.geometry.stroke_m);
  const pneumo::validate::SamplePlan plan(scenario.box, {.random_runs = 10000 - 129, .seed = 1});
  pneumo::validate::MonteCarloOptions options;
  options.threads = static_cast<int>(state.range(0));
  std::size_t runs = 0;
  for (auto _ : state) {
    const auto result = pneumo::validate::RunMonteCarlo(scenario, plan, options);
    runs += result.runs.size();
    benchmark::DoNotOptimize(result.runs.back().result.metrics.max_error_m);
  }
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarlo10000PaperRuns)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
