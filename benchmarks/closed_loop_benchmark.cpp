// One closed-loop run of the paper trajectory on the nominal-model plant with noisy sensors, at the
// integration step the tests accept (1 ms RK4 between 4 ms samples).
#include <benchmark/benchmark.h>

#include "pneumo/model/json_io.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/validate/closed_loop.hpp"

namespace {

void BM_ClosedLoopPaperTrajectory(benchmark::State& state) {
  const pneumo::model::Gains gains =
      pneumo::model::ReadGains(PNEUMO_SOURCE_DIR "/data/gains_hand_tuned.json");
  const pneumo::model::Trajectory trajectory =
      pneumo::model::PaperTrajectory(gains.model.geometry.stroke_m);
  pneumo::model::ModelPlantOptions options;
  options.sample_time_s = gains.controller.sample_time_s;
  pneumo::model::ModelPlant plant(gains.model, options);
  pneumo::model::TwistingLaw law(gains);
  pneumo::validate::ClosedLoopSimulator simulator(trajectory);
  const double samples = static_cast<double>(simulator.samples(options.sample_time_s));
  const double plant_steps = samples * options.sample_time_s / options.max_step_s;
  double error = 0;
  for (auto _ : state) {
    const auto result = simulator.Run(&plant, &law);
    error += result.metrics.max_error_m;
    benchmark::DoNotOptimize(error);
  }
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
  // Seconds per RK4 plant step (printed with an SI prefix: "90n" is 90 ns).
  state.counters["plant_step_s"] = benchmark::Counter(
      plant_steps * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ClosedLoopPaperTrajectory)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
