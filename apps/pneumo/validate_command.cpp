// pneumo validate: Monte Carlo of a gains file over the uncertainty box, a verdict from a spec,
// the validation block written back into the gains file, JUnit XML and a report with plots.
// Exit code: 0 pass, 1 fail, 2 error (main turns exceptions into 2).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "input_checks.hpp"
#include "process_group.hpp"
#include "stage_commands.hpp"
#include "text_to_stderr.hpp"
#include "validate_shards.hpp"
#include "verdicts.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/validation_block.hpp"
#include "pneumo/rig/rig_params.hpp"
#include "pneumo/validate/junit.hpp"
#include "pneumo/validate/metric_table.hpp"
#include "pneumo/validate/progress.hpp"
#include "pneumo/validate/report.hpp"
#include "pneumo/validate/validation.hpp"
#include "pneumo/validate/validation_json.hpp"

namespace pneumo::apps {
namespace {

nlohmann::json PathOrNull(const std::string& path) {
  return path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
}

std::string Percent(double x) { return std::to_string(static_cast<int>(std::lround(100 * x))); }

// The gains file's two blocks, read once (std::nullopt when absent).
struct Blocks {
  std::optional<model::CertificateBlock> certificate;
  std::optional<model::ValidationBlock> validation;
};

Blocks ReadBlocks(const model::Gains& gains, const std::string& path) {
  return {model::CertificateOf(gains, path), model::ValidationOf(gains, path)};
}

// Where the box of the validation block came from, said once: a block that validate wrote from
// an earlier block already reads "the validation block's box (SOURCE)"; that is unwrapped, not
// wrapped again, so validating a file over and over keeps SOURCE as the user first gave it.
std::string FromValidationBlock(std::string box_source) {
  static const std::string kWrapper = "the validation block's box (";
  while (box_source.size() > kWrapper.size() && box_source.compare(0, kWrapper.size(), kWrapper) == 0 &&
         box_source.back() == ')')
    box_source = box_source.substr(kWrapper.size(), box_source.size() - kWrapper.size() - 1);
  return kWrapper + box_source + ")";
}

// The box and where it came from: --box, else the box the validation block covered, else the
// certificate's box x box_fraction, else Table I.
model::UncertaintyBox ChooseBox(const ValidateArgs& args, const Blocks& blocks, std::string* source) {
  if (!args.box_path.empty()) {
    *source = "--box " + args.box_path;
    if (blocks.certificate) *source += " (instead of the certificate's box)";
    return model::ReadBox(args.box_path);
  }
  // What an earlier validation covered (tune validates the whole box and the envelope, which
  // its certificate, often box_fraction 0, does not describe).
  if (blocks.validation) {
    *source = FromValidationBlock(blocks.validation->box_source);
    return blocks.validation->box;
  }
  if (const auto& c = blocks.certificate) {
    if (!(c->box_fraction > 0.0))
      throw model::FormatError(args.gains_path + ": /certificate/box_fraction: 0 (the nominal model alone): "
                               "give the box to validate over with --box");
    char text[96];
    std::snprintf(text, sizeof text, "the certificate's box x box_fraction %.4g", c->box_fraction);
    *source = text;
    return validate::ScaledBox(c->box, c->box_fraction);
  }
  *source = "Table I (no certificate box, no --box)";
  return model::UncertaintyBox{};
}

std::string TrajectorySource(const ValidateArgs& args, const Blocks& blocks) {
  if (!args.trajectory_path.empty()) return args.trajectory_path;
  if (blocks.validation && blocks.validation->trajectory) return "the validation block's";
  return blocks.certificate && blocks.certificate->trajectory ? "the certificate's" : "the paper's";
}

// --trajectory, else the one the validation block ran, else the one the certificate was computed
// for, else the paper's.
model::Trajectory ChooseTrajectory(const ValidateArgs& args, const model::Gains& gains, const Blocks& blocks) {
  if (!args.trajectory_path.empty()) return model::ReadTrajectory(args.trajectory_path);
  if (blocks.validation && blocks.validation->trajectory) return *blocks.validation->trajectory;
  if (blocks.certificate && blocks.certificate->trajectory) return *blocks.certificate->trajectory;
  return model::PaperTrajectory(gains.model.geometry.stroke_m);
}

// What validate reruns of a block that no longer binds the gains is still what was run (its box,
// its trajectory): say so, the new block replaces it.
void NoteStaleBlocks(const model::Gains& gains, const std::string& path) {
  for (const std::string& stale : StaleBlocks(gains, path))
    std::printf("STALE (says nothing of these gains): %s\n", stale.c_str());
}

validate::Scenario MakeScenario(const ValidateArgs& args, const model::Gains& gains, const Blocks& blocks,
                                std::string* box_source) {
  validate::Scenario s;
  s.gains = gains;
  s.trajectory = ChooseTrajectory(args, gains, blocks);
  s.box = ChooseBox(args, blocks, box_source);
  s.plant = args.plant == "rig" ? validate::PlantKind::kRig : validate::PlantKind::kModel;
  s.rig = args.rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(args.rig_path);
  const std::string source = TrajectorySource(args, blocks);
  const std::string trajectory_name =
      !args.trajectory_path.empty() ? args.trajectory_path
      : source == "the paper's"     ? std::string("the paper's trajectory")
                                    : args.gains_path + ": " + source + " trajectory";
  CheckTrajectoryFits(s.trajectory, trajectory_name,
                      gains.model, args.gains_path + "'s model",
                      s.plant == validate::PlantKind::kRig ? &s.rig : nullptr);
  return s;
}

void PrintSummary(const validate::ValidationResult& r, const validate::Spec& spec) {
  std::printf("%-28s %10s %10s %10s %10s  %s\n", "metric", "p50", "p95", "p99", "max", "(sample)");
  for (const validate::MetricInfo& info : validate::MetricTable()) {
    const validate::MetricSummary& s = validate::SummaryOf(r.aggregates, std::string(info.name));
    const std::string label = std::string(info.name) + " [" + std::string(info.display_unit) + "]";
    std::printf("  %-26s %10.4g %10.4g %10.4g %10.4g  (%zu)\n", label.c_str(),
                s.p50 * info.display_scale, s.p95 * info.display_scale, s.p99 * info.display_scale,
                s.max * info.display_scale, s.max_index);
  }
  std::printf("rules:\n");
  for (const validate::RuleOutcome& o : r.verdict.rules) {
    const validate::MetricInfo info = *validate::FindMetric(o.rule.metric);
    std::string limit;
    char text[64];
    if (o.rule.min) std::snprintf(text, sizeof text, ">= %.4g ", *o.rule.min * info.display_scale), limit += text;
    if (o.rule.max) std::snprintf(text, sizeof text, "<= %.4g ", *o.rule.max * info.display_scale), limit += text;
    std::printf("  %-20s %-22s %s%-4s %5zu failing, worst %.4g (sample %zu)  %s\n", o.rule.name.c_str(),
                o.rule.metric.c_str(), limit.c_str(), std::string(info.display_unit).c_str(), o.failures,
                o.worst_value * info.display_scale, o.worst_index, o.failures ? "FAIL" : "ok");
  }
  if (r.worst_case) {
    const validate::FalsifyResult& w = *r.worst_case;
    std::printf("worst case: %zu simulations from sample %zu (%.3f mm): max |e| %.3f mm at mass %.1f kg, "
                "broken rules:",
                w.simulations, w.start_indices.front(), 1e3 * w.start_max_error_m,
                1e3 * w.result.metrics.max_error_m, validate::TrueMass_kg(r.scenario, w.worst));
    if (w.broken_rules.empty()) std::printf(" none");
    for (const std::string& b : w.broken_rules) std::printf(" %s", b.c_str());
    std::printf("\n");
  }
  std::printf("verdict: %s: %zu of %zu runs fail; %.0f %% upper bound on the failure probability %.4g "
              "(limit %.4g)\n",
              r.verdict.pass ? "PASS" : "FAIL", r.verdict.failures, r.verdict.runs, 100 * spec.confidence,
              r.verdict.failure_probability_upper, spec.max_failure_probability);
  for (const std::string& reason : r.verdict.reasons) std::printf("  - %s\n", reason.c_str());
}

// --replay K writes into --report, else replay_K.
std::string ReplayDirectory(const ValidateArgs& args) {
  return args.report_dir.empty() ? "replay_" + std::to_string(*args.replay) : args.report_dir;
}

// No output over an input or over another output (before the gains file is read).
void CheckValidateFilesApart(const ValidateArgs& args) {
  std::vector<CommandPath> inputs = {{args.gains_path, "the gains file being validated"},
                                     {args.box_path, "the --box file"},
                                     {args.spec_path, "the --spec file"},
                                     {args.trajectory_path, "the --trajectory file"},
                                     {args.rig_path, "the --rig file"}};
  for (const std::string& part : args.merge) inputs.push_back({part, "a --merge part"});
  std::vector<CommandPath> outputs = {{args.part_output, "-o"}, {args.junit_path, "--junit"}};
  if (args.replay && args.report_dir.empty())
    outputs.push_back({ReplayDirectory(args), "the replay's directory", /* directory = */ true});
  else
    outputs.push_back({args.report_dir, "--report", /* directory = */ true});
  CheckOutputsApart(inputs, outputs);
}

int RunReplay(ValidateArgs args, const model::Gains& gains, const validate::Spec& spec) {
  TextToStderr text(args.json);
  // Unless flags say otherwise, replay what the validation block says was run.
  const Blocks blocks = ReadBlocks(gains, args.gains_path);
  std::string from_block;
  if (const auto& v = blocks.validation) {
    if (!args.given_runs) args.runs = v->random_runs, from_block += " runs";
    if (!args.given_seed) args.seed = v->seed, from_block += " seed";
    if (!args.given_sampling) args.sampling = v->sampling_method, from_block += " sampling";
    if (!args.given_plant) args.plant = v->plant, from_block += " plant";
    if (v->trajectory && args.trajectory_path.empty()) from_block += " trajectory";
  }
  NoteStaleBlocks(gains, args.gains_path);
  std::string box_source;
  validate::Scenario scenario = MakeScenario(args, gains, blocks, &box_source);
  if (blocks.validation && args.box_path.empty()) box_source = "the validation block's box";
  const std::string replay_dir = ReplayDirectory(args);
  CheckOutputDirectory(args.report_dir.empty() ? "the replay's directory" : "--report", replay_dir);
  scenario.metrics.sliding_band_m_s = spec.sliding_band_m_s;
  validate::SamplingOptions sampling{args.runs, args.seed, validate::ParseSamplingMethod(args.sampling), true};
  const validate::SamplePlan plan(scenario.box, sampling);
  validate::Trace trace;
  const validate::RunRecord run = validate::ReplaySample(scenario, plan, *args.replay, &trace);
  if (!from_block.empty()) std::printf("from the validation block:%s\n", from_block.c_str());
  std::printf("sample %zu of %zu (%s, %s plant, seed %llu, %zu random %s), true mass %.2f kg, sensor seed %llu\n",
              run.sample.index, plan.size(), validate::ToString(run.sample.kind).c_str(), args.plant.c_str(),
              static_cast<unsigned long long>(args.seed), args.runs, args.sampling.c_str(),
              validate::TrueMass_kg(scenario, run.sample.perturbation),
              static_cast<unsigned long long>(run.sample.sensor_seed));
  for (const validate::MetricInfo& info : validate::MetricTable())
    std::printf("  %-28s %10.4g %s\n", std::string(info.name).c_str(), info.value(run.result) * info.display_scale,
                std::string(info.display_unit).c_str());
  validate::ReportOptions ro{args.gains_path, box_source, args.command_line, "", "gnuplot"};
  const validate::ReportOutcome out = validate::WriteReplay(replay_dir, scenario, spec, run, trace, ro);
  std::printf("wrote %s (%s)\n", out.markdown_path.c_str(),
              out.plots_ok ? ("time series and " + std::to_string(out.pngs.size()) + " plots").c_str()
                           : ("no plots: " + out.plot_message).c_str());
  const auto broken = validate::BrokenRules(spec, run.result);
  std::printf("sample %zu %s the spec", run.sample.index, broken.empty() ? "passes" : "FAILS");
  for (const std::string& b : broken) std::printf(" %s", b.c_str());
  std::printf("\n");
  if (args.json) {
    text.Restore();
    std::cout << nlohmann::json{{"gains", args.gains_path}, {"passed", broken.empty()},
                                {"replay", validate::RunToJson(scenario, spec, run)},
                                {"report", out.markdown_path}}.dump()
              << "\n";
  }
  return broken.empty() ? 0 : 1;
}

}  // namespace

std::string ValidateCommandLine(const ValidateArgs& a) {
  std::string c = "pneumo validate " + a.gains_path;
  if (a.merge.empty()) c += " --plant " + a.plant;  // a merge runs what its parts say
  if (!a.box_path.empty()) c += " --box " + a.box_path;
  if (!a.spec_path.empty()) c += " --spec " + a.spec_path;
  if (a.merge.empty())
    c += " --runs " + std::to_string(a.runs) + " --seed " + std::to_string(a.seed) + " --sampling " + a.sampling;
  if (a.threads > 0) c += " --threads " + std::to_string(a.threads);
  if (a.falsify > 0) c += " --falsify " + std::to_string(a.falsify);
  if (a.replay) c += " --replay " + std::to_string(*a.replay);
  if (!a.trajectory_path.empty()) c += " --trajectory " + a.trajectory_path;
  if (!a.rig_path.empty()) c += " --rig " + a.rig_path;
  if (!a.report_dir.empty()) c += " --report " + a.report_dir;
  if (!a.junit_path.empty()) c += " --junit " + a.junit_path;
  if (a.no_write) c += " --no-write";
  if (!a.shard.empty()) c += " --shard " + a.shard + " -o " + a.part_output;
  if (!a.merge.empty()) c += " --merge";
  for (const std::string& part : a.merge) c += " " + part;
  return c;
}

int RunValidate(const ValidateArgs& args) {
  CheckValidateFilesApart(args);
  const model::Gains gains = model::ReadGains(args.gains_path);
  if (!args.merge.empty()) return RunValidateMerge(args, gains);
  const validate::Spec spec = args.spec_path.empty() ? validate::DefaultSpec() : validate::ReadSpec(args.spec_path);
  if (args.replay) return RunReplay(args, gains, spec);
  TextToStderr text(args.json);

  const Blocks blocks = ReadBlocks(gains, args.gains_path);
  NoteStaleBlocks(gains, args.gains_path);
  std::string box_source;
  const validate::Scenario scenario = MakeScenario(args, gains, blocks, &box_source);
  if (!args.shard.empty())
    return RunValidateShard(args, scenario, spec, box_source, TrajectorySource(args, blocks));
  CheckValidateOutputs(args);
  validate::ValidationOptions options;
  options.sampling = {args.runs, args.seed, validate::ParseSamplingMethod(args.sampling), true};
  options.threads = args.threads > 0 ? args.threads
                                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.falsify_budget = args.falsify;
  options.keep_traces_below = args.report_dir.empty() ? 0 : kReportTraces;
  validate::ProgressLine progress("runs", validate::ProgressLine::StderrIsTerminal());
  options.progress = [&progress](std::size_t done, std::size_t total) { progress.Update(done, total); };
  options.distribution = ProcessDistribution();
  const validate::ValidationResult r = validate::Validate(scenario, spec, options);
  progress.Finish();
  text.Restore();  // ReportValidation sets the text aside itself (it serves --merge too)
  return ReportValidation(args, r, spec, box_source, TrajectorySource(args, blocks));
}

void CheckValidateOutputs(const ValidateArgs& args) {
  // Every output before the runs: a failing command leaves them all as they were.
  if (!args.no_write) CheckOutput("the gains file", args.gains_path);
  if (!args.junit_path.empty()) CheckOutput("--junit", args.junit_path);
  if (!args.report_dir.empty()) CheckOutputDirectory("--report", args.report_dir);
}

int ReportValidation(const ValidateArgs& args, const validate::ValidationResult& r, const validate::Spec& spec,
                     const std::string& box_source, const std::string& trajectory_source) {
  TextToStderr text(args.json);
  const model::Gains& gains = r.scenario.gains;
  const auto& b = r.scenario.box;
  std::printf("pneumo validate %s: %s plant, %zu runs (1 nominal + %zu corners + %zu %s), seed %llu, "
              "%d threads, %.2f s\n",
              args.gains_path.c_str(), args.plant.c_str(), r.monte_carlo.runs.size(), validate::kCornerCount,
              args.runs, args.sampling.c_str(), static_cast<unsigned long long>(args.seed), r.monte_carlo.threads,
              r.monte_carlo.wall_time_s);
  std::printf("box: %s: mass ±%s %%, viscous ±%s %%, dry friction ±%s %%, phi ±%s %%, psi ±%s %% "
              "(true mass %.1f-%.1f kg)\n",
              box_source.c_str(), Percent(b.mass_rel).c_str(), Percent(b.viscous_rel).c_str(),
              Percent(b.dry_friction_rel).c_str(), Percent(b.phi_rel).c_str(), Percent(b.psi_rel).c_str(),
              gains.model.mechanics.mass_kg * (1 - b.mass_rel), gains.model.mechanics.mass_kg * (1 + b.mass_rel));
  if (b.phi_abs_kg_per_s > 0)
    std::printf("box: phi also ± %.3g g/s absolute per chamber\n", 1e3 * b.phi_abs_kg_per_s);
  std::printf("trajectory: %s, %zu segments, %.3g s\n", trajectory_source.c_str(),
              r.scenario.trajectory.segments().size(), r.scenario.trajectory.duration_s());
  PrintSummary(r, spec);
  if (!IsLeader()) return r.verdict.pass ? 0 : 1;  // rank 0 writes the files

  // The report and the JUnit file first, the gains file last: when one of them fails, the
  // gains file keeps its earlier validation block.
  std::string report_path;
  if (!args.report_dir.empty()) {
    char hint[160];
    std::snprintf(hint, sizeof hint, "--plant %s --runs %zu --seed %llu --sampling %s", args.plant.c_str(),
                  args.runs, static_cast<unsigned long long>(args.seed), args.sampling.c_str());
    validate::ReportOptions ro{args.gains_path, box_source, args.command_line, hint, "gnuplot"};
    const validate::ReportOutcome out = validate::WriteReport(args.report_dir, r, spec, ro);
    report_path = out.markdown_path;
    if (out.plots_ok)
      std::printf("wrote %s with %zu plots\n", out.markdown_path.c_str(), out.pngs.size());
    else
      std::printf("wrote %s WITHOUT plots: %s\n", out.markdown_path.c_str(), out.plot_message.c_str());
  }
  if (!args.junit_path.empty()) {
    validate::WriteJUnit(args.junit_path, r, spec, args.gains_path);
    std::printf("wrote %s\n", args.junit_path.c_str());
  }
  if (args.junit_suite) *args.junit_suite = validate::ValidationSuite(r, spec, args.gains_path);
  const nlohmann::json block = validate::ValidationBlock(r, spec, box_source);
  if (!args.no_write) {
    validate::WriteValidationIntoGains(args.gains_path, block);
    std::printf("wrote the validation block into %s\n", args.gains_path.c_str());
  }
  if (args.json) {
    // The block as written into the gains file (verdict, counts, bound, aggregates, failing and
    // worst runs), and where the other outputs went.
    text.Restore();
    std::cout << nlohmann::json{{"gains", args.gains_path},
                                {"passed", r.verdict.pass},
                                {"runs", r.verdict.runs},
                                {"failures", r.verdict.failures},
                                {"failure_probability_upper", r.verdict.failure_probability_upper},
                                {"wrote_validation_block", !args.no_write},
                                {"junit", PathOrNull(args.junit_path)},
                                {"report", PathOrNull(report_path)},
                                {"validation", block}}.dump()
              << "\n";
  }
  return r.verdict.pass ? 0 : 1;
}


Command AddValidateCommand(CLI::App* app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app->add_subcommand(
      "validate",
      "Monte Carlo of a gains file over the uncertainty box (nominal, the 2^7 corners, random\n"
      "samples), a verdict from a spec with a Clopper-Pearson bound, an optional worst-case search;\n"
      "writes the validation block into the gains file. Exit 0 pass, 1 fail, 2 error. Example:\n"
      "  pneumo validate gains.json --plant rig --runs 1000 --report report/ --junit validate.xml");
  cmd->add_option("gains", args->gains_path, "pneumo.gains/1 file (its validation block is rewritten)")
      ->required()->check(CLI::ExistingFile);
  auto* plant = cmd->add_option("--plant", args->plant, "model: the perturbed nominal model; rig: the virtual rig, scaled")
      ->check(CLI::IsMember({"model", "rig"}));
  cmd->add_option("--box", args->box_path, "pneumo.box/1 (default: the validation block's box, else the certificate's box x box_fraction, else Table I)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--spec", args->spec_path, "pneumo.spec/1 pass rule (default: built in, = data/spec_default.json)")
      ->check(CLI::ExistingFile);
  auto* runs = cmd->add_option("--runs", args->runs, "random samples, besides the nominal and the 128 corners")
      ->check(NotNegative())->check(CLI::Range(std::size_t{0}, std::size_t{10000000}));
  auto* seed = cmd->add_option("--seed", args->seed, "master seed: sample i uses a generator seeded from (seed, i)")->check(NotNegative());
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores); results do not depend on it")
      ->check(CLI::Range(0, 256));
  auto* sampling = cmd->add_option("--sampling", args->sampling, "random samples: lhs (Latin hypercube) or uniform")
      ->check(CLI::IsMember({"lhs", "uniform"}));
  cmd->add_option("--report", args->report_dir, "directory for report.md and the figures, PNG and SVG (or the replay's files)");
  cmd->add_option("--junit", args->junit_path, "write JUnit XML: one test case per rule");
  cmd->add_option("--replay", args->replay, "rerun sample K alone; writes its time series and plots")->check(NotNegative());
  cmd->add_option("--falsify", args->falsify, "worst-case search over the box with this many simulations")->check(NotNegative())
      ->check(CLI::Range(std::size_t{0}, std::size_t{100000000}));
  cmd->add_option("--trajectory", args->trajectory_path, "pneumo.trajectory/1 file (default: the certificate's, else the paper's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--rig", args->rig_path, "pneumo.rig/1 parameters for --plant rig")->check(CLI::ExistingFile);
  cmd->add_flag("--no-write", args->no_write, "do not write the validation block into the gains file");
  cmd->add_flag("--json", args->json,
                "print the validation block (verdict, counts, bound, aggregates, failing runs) and the "
                "outputs as one JSON object; the text goes to stderr");
  AddShardOptions(cmd, args.get());
  return {cmd, [args, plant, runs, seed, sampling] {
            args->given_plant = plant->count() > 0;
            args->given_runs = runs->count() > 0;
            args->given_seed = seed->count() > 0;
            args->given_sampling = sampling->count() > 0;
            args->command_line = ValidateCommandLine(*args);
            return RunValidate(*args);
          }};
}

}  // namespace pneumo::apps
