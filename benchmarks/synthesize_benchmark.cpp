// Synthesis on the data model with the Table I box: certified bounds (gap < 5 %) at the paper's
// lambda, and the whole gain synthesis (domain, gain model, fraction search, certification).
#include <benchmark/benchmark.h>

#include "pneumo/model/json_io.hpp"
#include "pneumo/synthesize/synthesize.hpp"

namespace {

using namespace pneumo;

void BM_CertifiedBoundsTableI(benchmark::State& state) {
  const model::Model m = model::ReadModel(PNEUMO_SOURCE_DIR "/data/nominal_model.json");
  const model::UncertaintyBox box = model::ReadBox(PNEUMO_SOURCE_DIR "/data/box_table1.json");
  const synthesize::Domain domain = synthesize::PaperDomain(m, model::PaperTrajectory(0.5));
  for (auto _ : state) {
    const auto b = synthesize::ComputeBounds(m, box, 1.0, domain, 15.0);
    state.counters["C_gap"] = b.C.relative_gap();
    state.counters["C_upper"] = b.C.upper;
    benchmark::DoNotOptimize(b);
  }
}
BENCHMARK(BM_CertifiedBoundsTableI)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SynthesizeTableI(benchmark::State& state) {
  const model::Model m = model::ReadModel(PNEUMO_SOURCE_DIR "/data/nominal_model.json");
  const model::UncertaintyBox box = model::ReadBox(PNEUMO_SOURCE_DIR "/data/box_table1.json");
  synthesize::SynthesizeOptions o;
  o.domain_kind = state.range(0) ? synthesize::DomainKind::kTube : synthesize::DomainKind::kPaper;
  for (auto _ : state) {
    const auto r = synthesize::Synthesize(m, box, model::PaperTrajectory(0.5), o);
    state.counters["found"] = r.found;
    state.counters["box_fraction"] = r.box_fraction;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SynthesizeTableI)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

// What the pipeline runs: the model and box identified from the sample logs, the gentle
// trajectory's tube (no gains exist on the paper's: that case is the cheap "none" above).
void BM_SynthesizeIdentifiedGentleTube(benchmark::State& state) {
  const model::Model m = model::ReadModel(PNEUMO_SOURCE_DIR "/data/identified_model.json");
  const model::UncertaintyBox box = model::ReadBox(PNEUMO_SOURCE_DIR "/data/identified_box.json");
  const model::Trajectory gentle = model::ReadTrajectory(PNEUMO_SOURCE_DIR "/data/trajectory_gentle.json");
  synthesize::SynthesizeOptions o;
  o.domain_kind = synthesize::DomainKind::kTube;
  for (auto _ : state) {
    const auto r = synthesize::Synthesize(m, box, gentle, o);
    state.counters["found"] = r.found;
    state.counters["box_fraction"] = r.box_fraction;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SynthesizeIdentifiedGentleTube)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
