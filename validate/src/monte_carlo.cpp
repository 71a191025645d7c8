#include "pneumo/validate/monte_carlo.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "pneumo/model/errors.hpp"

namespace pneumo::validate {
namespace {

void KeepCompact(const Trace& trace, CompactTrace* out) {
  out->error_m.resize(trace.t_s.size());
  out->u_V.resize(trace.t_s.size());
  for (std::size_t k = 0; k < trace.t_s.size(); ++k) {
    out->error_m[k] = static_cast<float>(trace.true_y_m[k] - trace.y_ref_m[k]);
    out->u_V[k] = static_cast<float>(trace.u_V[k]);
  }
}

// Every sample `at(i)`, i < total, on the workers; results by index.
template <typename SampleAt>
MonteCarloResult RunIndexed(const Scenario& scenario, std::size_t total, const SampleAt& at,
                            const MonteCarloOptions& options) {
  PNEUMO_THROW_UNLESS(options.threads >= 1, "RunMonteCarlo: threads must be >= 1");
  const auto start = std::chrono::steady_clock::now();
  MonteCarloResult result;
  result.runs.resize(total);
  result.traces.resize(std::min(total, options.keep_traces_below));
  const int threads = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(options.threads), std::max<std::size_t>(total, 1)));
  result.threads = threads;

  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&] {
    try {
      // Per worker: the law and the metrics workspace are built once and reset by each run.
      model::TwistingLaw law(scenario.gains);
      ClosedLoopSimulator simulator(scenario.trajectory, scenario.metrics);
      Trace trace;
      for (std::size_t i = next++; i < total && !failed; i = next++) {
        const Sample sample = at(i);
        const bool keep = i < result.traces.size();
        result.runs[i] = {sample, RunPoint(scenario, sample.perturbation, sample.sensor_seed,
                                           &simulator, &law, keep ? &trace : nullptr)};
        if (keep) KeepCompact(trace, &result.traces[i]);
        const std::size_t d = ++done;
        if (options.progress) options.progress(d, total);
      }
    } catch (...) {
      const std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

MonteCarloResult RunMonteCarlo(const Scenario& scenario, const SamplePlan& plan,
                               const MonteCarloOptions& options) {
  return RunIndexed(scenario, plan.size(), [&plan](std::size_t i) { return plan.At(i); }, options);
}

MonteCarloResult RunSamples(const Scenario& scenario, const std::vector<Sample>& samples,
                            const MonteCarloOptions& options) {
  return RunIndexed(scenario, samples.size(), [&samples](std::size_t i) { return samples[i]; },
                    options);
}

RunRecord ReplaySample(const Scenario& scenario, const SamplePlan& plan, std::size_t index,
                       Trace* trace) {
  const Sample sample = plan.At(index);
  model::TwistingLaw law(scenario.gains);
  ClosedLoopSimulator simulator(scenario.trajectory, scenario.metrics);
  return {sample, RunPoint(scenario, sample.perturbation, sample.sensor_seed, &simulator, &law,
                           trace)};
}

}  // namespace pneumo::validate
