// Tune on the sample data, as the pipeline runs it: the model identified from the sample logs
// (data/identified_*.json, made by data/regenerate.sh), its box widened to 15-50 kg, the paper's
// and the gentle trajectory, two threads.
#include <benchmark/benchmark.h>

#include "pneumo/model/json_io.hpp"
#include "pneumo/tune/envelope.hpp"
#include "pneumo/tune/tune.hpp"

namespace {

using namespace pneumo;

void BM_TuneSampleData(benchmark::State& state) {
  model::Model m = model::ReadModel(PNEUMO_SOURCE_DIR "/data/identified_model.json");
  model::UncertaintyBox box = model::ReadBox(PNEUMO_SOURCE_DIR "/data/identified_box.json");
  tune::WidenMass({15.0, 50.0}, &m, &box);
  validate::Scenario base;
  base.gains.model = m;
  base.box = box;
  base.trajectory = state.range(0) ? model::ReadTrajectory(PNEUMO_SOURCE_DIR "/data/trajectory_gentle.json")
                                   : model::PaperTrajectory(m.geometry.stroke_m);
  tune::TuneOptions o;
  o.spec = validate::DefaultSpec();
  o.threads = 2;
  for (auto _ : state) {
    const tune::TuneResult r = tune::Tune(base, o);
    state.counters["objective"] = r.final.objective;
    state.counters["simulations"] = static_cast<double>(r.simulations);
    state.counters["rounds"] = static_cast<double>(r.rounds.size());
    state.counters["sims_per_s"] = static_cast<double>(r.simulations) / r.wall_time_s;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_TuneSampleData)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
