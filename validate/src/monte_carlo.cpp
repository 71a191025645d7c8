#include "pneumo/validate/monte_carlo.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "pneumo/model/errors.hpp"
#include "parallel_tasks.hpp"
#include "run_codec.hpp"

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

// The samples `at(i)` for i = first, first + stride, ... < total, on this process's workers;
// results at their index in *result (sized `total`). The first error a run throws, else null.
template <typename SampleAt>
std::exception_ptr RunLocal(const Scenario& scenario, std::size_t total, const SampleAt& at,
                            const MonteCarloOptions& options, std::size_t first, std::size_t stride,
                            MonteCarloResult* result) {
  const std::size_t mine = first < total ? (total - first + stride - 1) / stride : 0;
  const int threads = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(options.threads), std::max<std::size_t>(mine, 1)));
  result->threads = threads;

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
      for (std::size_t k = next++; k < mine && !failed; k = next++) {
        const std::size_t i = first + k * stride;
        const Sample sample = at(i);
        const bool keep = i < result->traces.size();
        result->runs[i] = {sample, RunPoint(scenario, sample.perturbation, sample.sensor_seed,
                                            &simulator, &law, keep ? &trace : nullptr)};
        if (keep) KeepCompact(trace, &result->traces[i]);
        const std::size_t d = ++done;
        if (options.progress) options.progress(d, mine);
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
  return error;
}

// This process's share (positions rank, rank + size, ...), then every process's, gathered:
// each process ends with every run (and trace) at its index. A run that threw on any process
// throws on every one (the lowest rank's message), so that none waits for the others.
template <typename SampleAt>
void RunDistributed(const Scenario& scenario, std::size_t total, const SampleAt& at,
                    const MonteCarloOptions& options, const Distribution& d, MonteCarloResult* result) {
  const auto rank = static_cast<std::size_t>(d.rank()), size = static_cast<std::size_t>(d.size());
  const std::exception_ptr error = RunLocal(scenario, total, at, options, rank, size, result);
  detail::Share share;
  if (error) {
    share.ok = false;
    share.error = detail::What(error);
  } else {
    share.threads = result->threads;
    for (std::size_t i = rank; i < total; i += size) {
      share.positions.push_back(i);
      share.results.push_back(result->runs[i].result);
    }
    for (std::size_t i = rank; i < result->traces.size(); i += size) {
      share.trace_positions.push_back(i);
      share.traces.push_back(result->traces[i]);
    }
  }
  const std::vector<std::string> all = d.AllGather(detail::EncodeShare(share));
  std::vector<detail::Share> shares;
  for (const std::string& bytes : all) shares.push_back(detail::DecodeShare(bytes));
  for (std::size_t r = 0; r < shares.size(); ++r)
    if (!shares[r].ok)
      throw std::runtime_error(r == rank ? shares[r].error
                                         : shares[r].error + " (on process " + std::to_string(r) + ")");
  result->threads = 0;
  for (std::size_t r = 0; r < shares.size(); ++r) {
    const detail::Share& s = shares[r];
    result->threads += s.threads;
    if (r == rank) continue;
    for (std::size_t k = 0; k < s.positions.size(); ++k) {
      PNEUMO_CHECK(s.positions[k] < total);
      result->runs[s.positions[k]] = {at(s.positions[k]), s.results[k]};
    }
    for (std::size_t k = 0; k < s.trace_positions.size(); ++k) {
      PNEUMO_CHECK(s.trace_positions[k] < result->traces.size());
      result->traces[s.trace_positions[k]] = s.traces[k];
    }
  }
}

// Every sample `at(i)`, i < total, on the workers (of every process); results by index.
template <typename SampleAt>
MonteCarloResult RunIndexed(const Scenario& scenario, std::size_t total, const SampleAt& at,
                            const MonteCarloOptions& options) {
  PNEUMO_THROW_UNLESS(options.threads >= 1, "RunMonteCarlo: threads must be >= 1");
  const auto start = std::chrono::steady_clock::now();
  MonteCarloResult result;
  result.runs.resize(total);
  result.traces.resize(std::min(total, options.keep_traces_below));
  const Distribution* d = options.distribution;
  if (d != nullptr && d->size() > 1) {
    RunDistributed(scenario, total, at, options, *d, &result);
  } else if (const std::exception_ptr error = RunLocal(scenario, total, at, options, 0, 1, &result)) {
    std::rethrow_exception(error);
  }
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

Shard ParseShard(const std::string& text) {
  const auto fail = [&text]() -> Shard {
    throw std::invalid_argument("--shard: expected K/N with 0 <= K < N (e.g. 0/4 ... 3/4), found \"" +
                                text + "\"");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return fail();
  for (std::size_t k = 0; k < text.size(); ++k)
    if (k != slash && (text[k] < '0' || text[k] > '9')) return fail();
  if (slash > 9 || text.size() - slash - 1 > 9) return fail();  // up to 10^9 shards
  const Shard shard{std::stoul(text.substr(0, slash)), std::stoul(text.substr(slash + 1))};
  if (shard.count == 0 || shard.index >= shard.count) return fail();
  return shard;
}

MonteCarloResult RunShard(const Scenario& scenario, const SamplePlan& plan, const Shard& shard,
                          const MonteCarloOptions& options) {
  PNEUMO_THROW_UNLESS(shard.count >= 1 && shard.index < shard.count, "RunShard: bad shard");
  const std::size_t n = plan.size();
  const std::size_t total = shard.index < n ? (n - shard.index + shard.count - 1) / shard.count : 0;
  return RunIndexed(scenario, total,
                    [&plan, &shard](std::size_t j) { return plan.At(shard.index + j * shard.count); },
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
