// One control step of the runtime, law + safety (model::TwistingLaw::Step, then
// runtime::Supervisor::Check), on measurements recorded from the virtual rig tracking the paper
// trajectory. Target: p99.9 under 5 us. The percentiles are of single steps timed with
// CLOCK_MONOTONIC (its ~20 ns read included), reported as counters.

#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>

#include "pneumo/model/json_io.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/monotonic_clock.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/runtime/supervisor.hpp"

namespace {

using namespace pneumo;

struct Recorded {
  model::Gains gains;
  model::Trajectory trajectory = model::PaperTrajectory();
  std::vector<model::Measurement> measurements;
  std::vector<model::ReferencePoint> references;
};

const Recorded& Recording() {
  static const Recorded r = [] {
    Recorded rec;
    rec.gains.controller = {.law = "twisting", .alpha_m = 20.0, .alpha_M = 80.0,
                            .lambda_per_s = 30.0, .sample_time_s = 0.004, .u_max_V = 10.0};
    rec.gains.model = model::ReadModel(PNEUMO_SOURCE_DIR "/data/nominal_model.json");
    rig::VirtualRig plant(rig::DefaultRigParams(), {.seed = 1});
    plant.Reset(rec.trajectory.initial_position_m());
    model::TwistingLaw law(rec.gains);
    for (int k = 0; k < 1141; ++k) {
      const model::Measurement m = plant.Measure();
      const model::ReferencePoint ref = rec.trajectory.At(0.004 * k);
      rec.measurements.push_back(m);
      rec.references.push_back(ref);
      plant.Advance(law.Step(m, ref).u_V, 0.004);
    }
    return rec;
  }();
  return r;
}

std::int64_t Now() { return model::MonotonicNs(); }

void BM_ControlStep(benchmark::State& state) {
  const Recorded& rec = Recording();
  model::TwistingLaw law(rec.gains);
  runtime::Supervisor supervisor(runtime::DefaultSafetyLimits(rec.gains.model));
  std::vector<std::int64_t> step_ns;
  step_ns.reserve(1 << 22);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::int64_t t0 = Now();
    const model::LawOutput out = law.Step(rec.measurements[k], rec.references[k]);
    const runtime::Trip trip = supervisor.Check(rec.measurements[k], 1, false, out.u_V);
    benchmark::DoNotOptimize(out);
    benchmark::DoNotOptimize(trip);
    if (step_ns.size() < step_ns.capacity()) step_ns.push_back(Now() - t0);
    if (++k == rec.measurements.size()) k = 0;
  }
  std::sort(step_ns.begin(), step_ns.end());
  const auto at = [&](double q) {
    return static_cast<double>(step_ns[static_cast<std::size_t>(q * static_cast<double>(step_ns.size() - 1))]);
  };
  if (!step_ns.empty()) {
    state.counters["p50_ns"] = at(0.5);
    state.counters["p99_ns"] = at(0.99);
    state.counters["p99.9_ns"] = at(0.999);
    state.counters["max_ns"] = static_cast<double>(step_ns.back());
  }
}
BENCHMARK(BM_ControlStep)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
