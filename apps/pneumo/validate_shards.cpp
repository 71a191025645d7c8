// pneumo validate --shard K/N -o PART.json and pneumo validate GAINS --merge PART.json ...
#include "validate_shards.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "input_checks.hpp"
#include "process_group.hpp"
#include "verdicts.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/validate/metric_table.hpp"
#include "pneumo/validate/monte_carlo.hpp"
#include "pneumo/validate/progress.hpp"
#include "pneumo/validate/validation_json.hpp"
#include "pneumo/validate/validation_part.hpp"

namespace pneumo::apps {
namespace {

int Threads(int requested) {
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void Refuse(bool given, const char* flag, const char* why) {
  if (given) throw std::invalid_argument(std::string(flag) + ": not with " + why);
}

// The report's envelopes need the traces of the first samples, which parts do not carry: they
// are run again here (a few seconds), and a result that differs from the part's is said.
void RerunTraces(const validate::Scenario& scenario, const validate::SamplePlan& plan, int threads,
                 validate::MonteCarloResult* merged) {
  std::vector<validate::Sample> samples;
  for (std::size_t i = 0; i < std::min(plan.size(), kReportTraces); ++i) samples.push_back(plan.At(i));
  validate::MonteCarloOptions mc;
  mc.threads = threads;
  mc.keep_traces_below = samples.size();
  mc.distribution = ProcessDistribution();
  validate::MonteCarloResult again = validate::RunSamples(scenario, samples, mc);
  std::size_t differ = 0, first = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (validate::MetricsJson(again.runs[i].result) != validate::MetricsJson(merged->runs[i].result))
      if (differ++ == 0) first = i;
  if (differ > 0)
    std::fprintf(stderr, "pneumo validate --merge: %zu of the %zu samples run again for the report's envelopes "
                 "(first: sample %zu) differ from the parts' results (another build or CPU?): the block and "
                 "the verdict are the parts', the envelopes this machine's\n",
                 differ, samples.size(), first);
  merged->traces = std::move(again.traces);
}

}  // namespace

void AddShardOptions(CLI::App* cmd, ValidateArgs* args) {
  cmd->add_option("--shard", args->shard,
                  "K/N: run only the samples i with i mod N == K (K = 0 ... N-1) and write them to -o; "
                  "merge the N parts with --merge");
  cmd->add_option("-o,--output", args->part_output, "with --shard: the pneumo.validate_part/1 file to write");
  cmd->add_option("--merge", args->merge,
                  "the parts of every shard (pneumo.validate_part/1): the validation one process would "
                  "write, from them (the parts say what was run)")
      ->expected(1, -1)->check(CLI::ExistingFile);
}

int RunValidateShard(const ValidateArgs& args, const validate::Scenario& scenario_in, const validate::Spec& spec,
                     const std::string& box_source, const std::string& trajectory_source) {
  const char* why = "--shard: the merge (--merge) writes the validation, its report and JUnit file";
  Refuse(!args.report_dir.empty(), "--report", why);
  Refuse(!args.junit_path.empty(), "--junit", why);
  Refuse(args.falsify > 0, "--falsify", why);
  if (args.part_output.empty()) throw std::invalid_argument("--shard: give the part file to write with -o PART.json");
  const validate::Shard shard = validate::ParseShard(args.shard);
  CheckOutput("-o", args.part_output);

  validate::Scenario scenario = scenario_in;
  scenario.metrics.sliding_band_m_s = spec.sliding_band_m_s;  // as Validate runs it
  const validate::SamplingOptions sampling{args.runs, args.seed, validate::ParseSamplingMethod(args.sampling), true};
  const validate::SamplePlan plan(scenario.box, sampling);
  validate::MonteCarloOptions mc;
  mc.threads = Threads(args.threads);
  mc.distribution = ProcessDistribution();
  validate::ProgressLine progress("runs", validate::ProgressLine::StderrIsTerminal());
  mc.progress = [&progress](std::size_t done, std::size_t total) { progress.Update(done, total); };
  const validate::MonteCarloResult runs = validate::RunShard(scenario, plan, shard, mc);
  progress.Finish();
  const nlohmann::json part = validate::PartToJson(
      validate::PartSetup(scenario, spec, sampling, box_source, trajectory_source), args.gains_path, shard, runs);
  std::printf("pneumo validate %s --shard %zu/%zu: %s plant, %zu of %zu runs (samples %zu, %zu, ...), seed %llu, "
              "%d threads, %.2f s\n",
              args.gains_path.c_str(), shard.index, shard.count, args.plant.c_str(), runs.runs.size(), plan.size(),
              shard.index, shard.index + shard.count, static_cast<unsigned long long>(args.seed), runs.threads,
              runs.wall_time_s);
  if (IsLeader()) {
    model::WriteFileAtomically(args.part_output, part.dump() + "\n");
    std::printf("wrote %s (merge every shard's part with: pneumo validate %s --merge PART.json ...)\n",
                args.part_output.c_str(), args.gains_path.c_str());
  }
  return 0;
}

int RunValidateMerge(const ValidateArgs& args_in, const model::Gains& gains) {
  const char* why = "--merge: the parts say what was run (give it to the shards)";
  Refuse(args_in.given_plant, "--plant", why);
  Refuse(args_in.given_runs, "--runs", why);
  Refuse(args_in.given_seed, "--seed", why);
  Refuse(args_in.given_sampling, "--sampling", why);
  Refuse(!args_in.box_path.empty(), "--box", why);
  Refuse(!args_in.spec_path.empty(), "--spec", why);
  Refuse(!args_in.trajectory_path.empty(), "--trajectory", why);
  Refuse(!args_in.rig_path.empty(), "--rig", why);
  Refuse(args_in.replay.has_value(), "--replay", "--merge (replay a sample of the merged validation after it)");
  Refuse(!args_in.shard.empty(), "--shard", "--merge");
  Refuse(!args_in.part_output.empty(), "-o", "--merge (it writes the validation block into the gains file)");

  std::vector<validate::ValidationPart> parts;
  for (const std::string& path : args_in.merge) parts.push_back(validate::ReadPart(path));
  const validate::PartsSetup setup = validate::SetupOfParts(parts, gains, args_in.gains_path);
  const validate::SamplePlan plan(setup.scenario.box, setup.sampling);
  validate::MonteCarloResult merged = validate::MergeParts(parts, plan);
  for (const std::string& stale : StaleBlocks(gains, args_in.gains_path))
    std::printf("STALE (says nothing of these gains): %s\n", stale.c_str());
  CheckValidateOutputs(args_in);

  // The flags the summary, the report and the replay hint print: what the parts ran.
  ValidateArgs args = args_in;
  args.plant = validate::ToString(setup.scenario.plant);
  args.runs = setup.sampling.random_runs;
  args.seed = setup.sampling.seed;
  args.sampling = validate::ToString(setup.sampling.method);
  const int threads = Threads(args.threads);
  if (!args.report_dir.empty()) RerunTraces(setup.scenario, plan, threads, &merged);
  validate::ValidationOptions options;
  options.sampling = setup.sampling;
  options.threads = threads;
  options.falsify_budget = args.falsify;
  options.distribution = ProcessDistribution();
  const validate::ValidationResult r =
      validate::Conclude(setup.scenario, plan, std::move(merged), setup.spec, options);
  std::printf("merged %zu parts (shards 0 ... %zu of %zu) of %s\n", parts.size(), parts.size() - 1,
              parts.size(), parts.front().gains_file.c_str());
  return ReportValidation(args, r, setup.spec, setup.box_source, setup.trajectory_source);
}

}  // namespace pneumo::apps
