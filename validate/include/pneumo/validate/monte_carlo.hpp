// Monte Carlo over a SamplePlan: every sample's closed-loop run, on std::thread workers.
//
// Workers take sample indices from a shared counter and write results at their index: each run
// depends only on its own sample (factors and sensor seed), so the result is identical for any
// thread count and any scheduling. With a Distribution, each process runs its share of the
// indices and the results are gathered (distribution.hpp): identical for any number of processes.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "pneumo/validate/closed_loop.hpp"
#include "pneumo/validate/distribution.hpp"
#include "pneumo/validate/sampling.hpp"
#include "pneumo/validate/scenario.hpp"

namespace pneumo::validate {

struct RunRecord {
  Sample sample;
  RunResult result;
};

// The signed error y - y_ref and the command u of one run, per sample (for envelopes).
struct CompactTrace {
  std::vector<float> error_m;
  std::vector<float> u_V;
};

struct MonteCarloOptions {
  int threads{1};                  // >= 1
  // Runs with sample index < keep_traces_below keep their CompactTrace (memory: 8 bytes per
  // sample per run; 1141 samples for the paper's trajectory).
  std::size_t keep_traces_below{0};
  // Called from the workers after each run with (runs done, total); must be thread-safe.
  std::function<void(std::size_t, std::size_t)> progress;
  // Null: this process runs every sample. Else the runs are shared among its processes, each
  // with `threads` threads (progress counts this process's runs).
  const Distribution* distribution{nullptr};
};

struct MonteCarloResult {
  std::vector<RunRecord> runs;        // by sample index
  std::vector<CompactTrace> traces;   // by sample index, for index < keep_traces_below
  double wall_time_s{};
  int threads{};  // worker threads that ran the samples, over every process
};

// Throws what a run throws (the first one, after every worker has stopped).
MonteCarloResult RunMonteCarlo(const Scenario& scenario, const SamplePlan& plan,
                               const MonteCarloOptions& options);

// Any list of samples (points with their sensor seeds), run as RunMonteCarlo runs a plan: results
// by position in `samples`, identical for any thread count. Tune's scenario sets use it.
MonteCarloResult RunSamples(const Scenario& scenario, const std::vector<Sample>& samples,
                            const MonteCarloOptions& options);

// The samples of a plan that shard K of N runs: the indices i with i mod N == K.
struct Shard {
  std::size_t index{0};  // K, in [0, count)
  std::size_t count{1};  // N >= 1
};
// "K/N"; throws std::invalid_argument naming the text unless 0 <= K < N.
Shard ParseShard(const std::string& text);
// The shard's samples of `plan`, run as RunMonteCarlo runs them: runs (and traces) by position
// among the shard's samples, i.e. runs[j] is sample K + j N.
MonteCarloResult RunShard(const Scenario& scenario, const SamplePlan& plan, const Shard& shard,
                          const MonteCarloOptions& options);

// Sample `index` of the plan alone, with its full trace.
RunRecord ReplaySample(const Scenario& scenario, const SamplePlan& plan, std::size_t index,
                       Trace* trace);

}  // namespace pneumo::validate
