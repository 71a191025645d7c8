// pneumo pipeline: identify -> synthesize -> tune -> validate, with the files of formats.md between
// the steps, each step the very function its own command runs.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "input_checks.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/json_io.hpp"
#include "stage_commands.hpp"
#include "text_to_stderr.hpp"
#include "verdicts.hpp"
#include "pneumo/tune/envelope.hpp"
#include "pneumo/validate/junit.hpp"
#include "pneumo/validate/spec.hpp"

namespace pneumo::apps {
namespace {

struct PipelineArgs {
  std::vector<std::string> logs, flows, validate_on;
  std::string initial_path, output_dir, box_path, trajectory_path, spec_path;
  std::string domain{"tube"}, plant{"model"}, mass_range;
  // identify's --dead-volumes and --valve-lag-ms (its defaults)
  std::string dead_volumes{IdentifyArgs{}.dead_volumes}, valve_lag_ms{IdentifyArgs{}.valve_lag_ms};
  std::string phi_bound{IdentifyArgs{}.phi_bound};  // identify's --phi-bound
  std::size_t runs{1000}, budget{60000}, noise_draws{1}, noise_joins{TuneArgs{}.noise_joins};
  std::uint64_t seed{1};
  std::optional<int> threads;  // unset: each step's own default
  bool json{false};
};

void Step(const char* title) { std::printf("\n== %s\n", title); std::fflush(stdout); }

nlohmann::json PathOrNull(bool exists, const std::string& path) {
  return exists ? nlohmann::json(path) : nlohmann::json(nullptr);
}

std::size_t Failures(const validate::JUnitSuite& suite) {
  std::size_t n = 0;
  for (const validate::JUnitCase& c : suite.cases) n += c.failure.empty() ? 0 : 1;
  return n;
}

// The tune step's failure, empty when it passed: the tuned gains passing over only part of the
// box fails the case, saying where they pass and the worst run.
std::string TuneFailure(const model::Gains& tuned, int tune_rc) {
  if (tuned.tuning.contains("failure")) {
    const nlohmann::json& f = tuned.tuning.at("failure");
    char line[400];
    std::snprintf(line, sizeof line,
                  "the tuned gains pass over %.3g of the box only (bisection); worst run: sample %zu, true "
                  "mass %.2f kg, rule %s",
                  f.at("passing_box_fraction").get<double>(), f.at("worst_run").at("index").get<std::size_t>(),
                  f.at("worst_run").at("mass_kg").get<double>(), f.at("binding_rule").get<std::string>().c_str());
    return line;
  }
  return tune_rc == 0 ? "" : "the tuned gains fail their validation over the whole box";
}

std::string TuneDetails(const model::Gains& tuned) {
  char line[200];
  std::snprintf(line, sizeof line, "alpha_m %.6g, alpha_M %.6g m/s^3, lambda %.6g 1/s; worst normalized excess %.4g",
                tuned.controller.alpha_m, tuned.controller.alpha_M, tuned.controller.lambda_per_s,
                tuned.tuning.at("objective").get<double>());
  return line;
}

// DIR/junit.xml: the pipeline's own suite (a case per step, failing where the step failed: the
// identification, the tuned gains passing over only part of the box, the validation), then the
// validation's suite when it ran. Its failure count is 0 exactly when the pipeline exits 0.
void WriteJUnit(const std::string& path, const validate::JUnitSuite& steps,
                const std::optional<validate::JUnitSuite>& validation) {
  std::vector<validate::JUnitSuite> suites{steps};
  if (validation) suites.push_back(*validation);
  model::WriteFileAtomically(path, validate::JUnitXml("pneumo pipeline", suites));
  std::printf("wrote %s\n", path.c_str());
}

// No input among the files the pipeline writes into DIR, nor inside DIR/report.
void CheckPipelineFilesApart(const PipelineArgs& a) {
  std::vector<CommandPath> inputs = {{a.initial_path, "the --initial model"},
                                     {a.box_path, "the --box file"},
                                     {a.trajectory_path, "the --trajectory file"},
                                     {a.spec_path, "the --spec file"}};
  for (const std::string& path : a.logs) inputs.push_back({path, "a log being fitted"});
  for (const std::string& path : a.validate_on) inputs.push_back({path, "a --validate-on log"});
  for (const std::string& path : a.flows) inputs.push_back({path, "a --flow bench file"});
  std::vector<CommandPath> outputs;
  for (const char* file : {"model.json", "box.json", "certified_gains.json", "gains.json", "envelope_box.json",
                           "junit.xml"})
    outputs.push_back({a.output_dir + "/" + file, "--output"});
  outputs.push_back({a.output_dir + "/report", "--output", /* directory = */ true});
  CheckOutputsApart(inputs, outputs);
}

int RunPipeline(const PipelineArgs& a) {
  namespace fs = std::filesystem;
  CheckPipelineFilesApart(a);
  // Every input every step reads, and the output directory, are checked before identification
  // runs: a pipeline that fails on them leaves no half output folder.
  const model::Model initial = model::ReadModel(a.initial_path);
  for (const auto* paths : {&a.logs, &a.validate_on})
    for (const std::string& path : *paths)
      for (const model::RigLog& log : {model::ReadLog(path)}) {
        model::CheckPositionsWithinStroke(log, path, initial.geometry.stroke_m, a.initial_path);
        model::CheckPressuresWithinSupply(log, path, initial.supply_pressure_Pa, a.initial_path);
      }
  for (const std::string& path : a.flows) (void)model::ReadFlow(path);
  if (!a.mass_range.empty()) (void)tune::ParseMassRange(a.mass_range);
  {
    identify::IdentifyOptions unused;
    SetValveLag(a.valve_lag_ms, &unused);
  }
  if (!a.box_path.empty()) (void)model::ReadBox(a.box_path);
  if (!a.trajectory_path.empty())
    CheckTrajectoryFits(model::ReadTrajectory(a.trajectory_path), a.trajectory_path, initial, a.initial_path);
  if (!a.spec_path.empty()) (void)validate::ReadSpec(a.spec_path);
  CheckOutputDirectory("--output", a.output_dir);
  const std::string dir = a.output_dir;
  const std::string model_path = dir + "/model.json", box_path = dir + "/box.json",
                    certified_path = dir + "/certified_gains.json", gains_path = dir + "/gains.json",
                    envelope_path = dir + "/envelope_box.json";
  if (fs::is_directory(dir)) {
    for (const std::string& path : {model_path, box_path, certified_path, gains_path, envelope_path,
                                    dir + "/junit.xml"})
      CheckOutput("--output", path);
    if (fs::exists(dir + "/report")) CheckOutputDirectory("--output", dir + "/report");
  }
  fs::create_directories(a.output_dir);
  TextToStderr text(a.json);  // with --json the steps' text goes to stderr
  const std::string junit_path = dir + "/junit.xml";
  validate::JUnitSuite steps{"pneumo pipeline " + dir, 0.0, {{"output", dir}}, {}};
  std::optional<validate::JUnitSuite> validation_suite;
  nlohmann::json summary = {{"files", {{"model", nullptr}, {"box", nullptr}, {"certified_gains", nullptr},
                                       {"gains", nullptr}, {"envelope_box", nullptr}, {"report", nullptr},
                                       {"junit", junit_path}}}};
  // The JUnit file, the JSON (with --json) and the exit code, from the same cases.
  const auto finish = [&](int rc) {
    const std::size_t failures = Failures(steps) + (validation_suite ? Failures(*validation_suite) : 0);
    if (rc == 0 && failures > 0) rc = 1;
    WriteJUnit(junit_path, steps, validation_suite);
    if (a.json) {
      summary["passed"] = rc == 0;
      summary["exit_code"] = rc;
      summary["junit_failures"] = failures;
      text.Restore();
      std::cout << summary.dump() << "\n";
    }
    return rc;
  };
  const auto step_case = [&](const std::string& name, const std::string& failure, const std::string& details) {
    steps.cases.push_back({"pneumo.pipeline", name, failure, details});
  };

  Step("identify");
  IdentifyArgs id;
  id.logs = a.logs;
  id.initial_path = a.initial_path;
  id.flows = a.flows;
  id.validate_on = a.validate_on;
  id.trajectory_path = a.trajectory_path;  // the coverage report's operating trajectory
  id.box_out = box_path;
  id.output = model_path;
  id.dead_volumes = a.dead_volumes;
  id.phi_bound = a.phi_bound;
  id.valve_lag_ms = a.valve_lag_ms;
  if (a.threads) id.threads = *a.threads;
  if (const int rc = RunIdentify(id); rc != 0) {
    std::printf("pipeline: identification failed; stopping (nothing after %s was written but %s)\n",
                model_path.c_str(), junit_path.c_str());
    step_case("identify", "the identification failed (see its message); no later step ran", "");
    summary["steps"]["identify"] = {{"passed", false}};
    return finish(rc);
  }
  step_case("identify", "", "identified " + model_path + " and " + box_path);
  summary["steps"]["identify"] = {{"passed", true}};
  summary["files"]["model"] = model_path;
  summary["files"]["box"] = box_path;
  // The box the gains must hold over: the user's, else the one identified from the data.
  const std::string whole_box = a.box_path.empty() ? box_path : a.box_path;

  Step("synthesize (the certificate: gains that eq. 18 proves, for the largest box fraction)");
  SynthesizeArgs sy;
  sy.model_path = model_path;
  sy.box_path = whole_box;
  sy.trajectory_path = a.trajectory_path;
  sy.domain = a.domain;
  sy.output_path = certified_path;
  if (a.threads) sy.threads = *a.threads;
  const bool certified = RunSynthesize(sy) == 0;
  if (!certified)
    std::printf("pipeline: no certified gains; tuning starts from nothing\n");
  // Not a failure: the certificate says where eq. 18 proves, often nowhere; tune decides.
  nlohmann::json certified_fraction = nullptr;
  if (certified)
    certified_fraction = model::ReadGains(certified_path).certificate.at("box_fraction");
  step_case("synthesize", "",
            certified ? "certified gains for box fraction " + certified_fraction.dump() + " in " + certified_path
                      : "no gains satisfy eq. 18 on any fraction of the box (not a failure: tune starts from nothing)");
  summary["steps"]["synthesize"] = {{"certified", certified}, {"box_fraction", certified_fraction}};
  summary["files"]["certified_gains"] = PathOrNull(certified, certified_path);

  Step("tune (gains that meet the spec over the whole box, by robust simulation)");
  TuneArgs tu;
  tu.model_path = model_path;
  tu.box_path = whole_box;
  tu.trajectory_path = a.trajectory_path;
  tu.spec_path = a.spec_path;
  tu.plant = a.plant;
  tu.domain = a.domain;
  tu.mass_range = a.mass_range;
  if (certified) tu.start_path = certified_path;
  tu.budget = a.budget;
  tu.noise_draws = a.noise_draws;
  tu.noise_joins = a.noise_joins;
  tu.runs = a.runs;
  tu.seed = a.seed;
  tu.threads = a.threads.value_or(0);
  tu.output_path = gains_path;
  tu.command_line = "pneumo pipeline (tune step: pneumo tune " + model_path + " --box " + whole_box +
                    (a.trajectory_path.empty() ? "" : " --trajectory " + a.trajectory_path) +
                    (a.mass_range.empty() ? "" : " --mass-range " + a.mass_range) + ")";
  const int tune_rc = RunTune(tu);

  // The validation's box as a file, so that the report can be regenerated: the whole box with
  // the envelope (the gains' model holds the re-centred nominal mass).
  const model::Gains tuned = model::ReadGains(gains_path);
  model::WriteBox(envelope_path, model::BoxFromJson(tuned.tuning.at("envelope").at("box"), gains_path,
                                                    "/tuning/envelope/box"));
  summary["files"]["gains"] = gains_path;
  summary["files"]["envelope_box"] = envelope_path;
  step_case("tune", TuneFailure(tuned, tune_rc), TuneDetails(tuned));
  summary["steps"]["tune"] = {{"passed", TuneFailure(tuned, tune_rc).empty()},
                              {"controller", {{"alpha_m", tuned.controller.alpha_m},
                                              {"alpha_M", tuned.controller.alpha_M},
                                              {"lambda_per_s", tuned.controller.lambda_per_s}}},
                              {"objective", tuned.tuning.at("objective")},
                              {"failure", tuned.tuning.value("failure", nlohmann::json(nullptr))}};

  Step("validate (over the whole box and the envelope)");
  ValidateArgs va;
  va.gains_path = gains_path;
  va.plant = a.plant;
  va.box_path = envelope_path;
  va.spec_path = a.spec_path;
  va.runs = a.runs;
  va.seed = a.seed;
  va.threads = a.threads.value_or(0);
  va.trajectory_path = a.trajectory_path;
  va.report_dir = dir + "/report";
  va.junit_suite = &validation_suite.emplace();  // the pipeline writes junit.xml, with its own cases
  va.command_line = "pneumo pipeline (validate step)";
  const int validate_rc = RunValidate(va);
  const model::Gains gains = model::ReadGains(gains_path);
  step_case("validate", validate_rc == 0 ? "" : "the tuned gains fail validation over the whole box and the envelope",
            "see the suite " + validation_suite->name);
  summary["steps"]["validate"] = {{"passed", validate_rc == 0}};
  const int rc = validate_rc == 0 && Failures(steps) > 0 ? 1 : validate_rc;
  summary["files"]["report"] = dir + "/report/report.md";
  summary["certificate"] = {{"holds", gains.certificate.value("holds", false)},
                            {"box_fraction", gains.certificate.value("box_fraction", 0.0)}};
  summary["validation"] = gains.validation;
  std::printf("\npipeline: %s: model %s, box %s, gains %s (certificate, validation and tuning "
              "inside), report %s/report/report.md\n",
              rc == 0 ? "PASS" : "FAIL", model_path.c_str(), whole_box.c_str(), gains_path.c_str(),
              dir.c_str());
  PrintProvenAndShown(gains, gains_path);
  if (rc != 0 && gains.tuning.contains("failure")) {
    const nlohmann::json& f = gains.tuning.at("failure");
    std::printf("pipeline: no gains found pass over the whole box; the tuned gains pass on %.3g of it. "
                "Worst run: sample %zu, true mass %.2f kg, rule %s (see %s/report/report.md)\n",
                f.at("passing_box_fraction").get<double>(), f.at("worst_run").at("index").get<std::size_t>(),
                f.at("worst_run").at("mass_kg").get<double>(), f.at("binding_rule").get<std::string>().c_str(),
                dir.c_str());
  }
  return finish(rc);
}

}  // namespace

Command AddPipelineCommand(CLI::App* app) {
  auto a = std::make_shared<PipelineArgs>();
  CLI::App* cmd = app->add_subcommand(
      "pipeline",
      "identify -> synthesize -> tune -> validate in one command. Writes DIR/model.json, DIR/box.json\n"
      "(identified), DIR/certified_gains.json (synthesize), DIR/gains.json (tuned: certificate,\n"
      "validation and tuning inside), DIR/envelope_box.json, DIR/report/ and DIR/junit.xml.\n"
      "Exit 0 when the tuned gains pass validation over the whole box (and --mass-range), 1 if not\n"
      "(or when identification fails), 2 on an error; junit.xml fails exactly when the exit is not 0.\n"
      "Example:\n  pneumo pipeline data/logs/tracking_17kg.csv data/logs/tracking_27kg.csv \\\n"
      "      --initial data/nominal_model.json --flow data/flow_bench_P.csv data/flow_bench_N.csv \\\n"
      "      --validate-on data/logs/tracking_47kg_validation.csv -o out/pipeline");
  cmd->add_option("logs", a->logs, "pneumo.log/1 identification logs")->required()->check(CLI::ExistingFile)->default_str("");
  cmd->add_option("--initial", a->initial_path, "pneumo.model/1: geometry, gas, supply (measured) and first guesses")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--flow", a->flows, "pneumo.flow/1 flow-bench files")->check(CLI::ExistingFile)->default_str("");
  cmd->add_option("--validate-on", a->validate_on, "held-out logs")->check(CLI::ExistingFile)->default_str("");
  cmd->add_option("-o,--output", a->output_dir, "output directory")->required();
  cmd->add_option("--box", a->box_path, "pneumo.box/1 to use instead of the identified box")
      ->check(CLI::ExistingFile);
  cmd->add_option("--trajectory", a->trajectory_path, "pneumo.trajectory/1 (default: the paper's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--domain", a->domain, "synthesis domain")->check(CLI::IsMember({"paper", "tube"}));
  cmd->add_option("--plant", a->plant, "validation plant")->check(CLI::IsMember({"model", "rig"}));
  cmd->add_option("--spec", a->spec_path, "pneumo.spec/1 pass rule (default: data/spec_default.json's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--runs", a->runs, "random Monte Carlo runs (plus nominal and corners)")->check(NotNegative())
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000000}))->capture_default_str();
  cmd->add_option("--mass-range", a->mass_range, "payload envelope LO:HI in kg: widens the box's mass bound");
  cmd->add_option("--budget", a->budget, "closed-loop simulations of tune's search")->check(NotNegative())
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}))->capture_default_str();
  cmd->add_option("--noise-draws", a->noise_draws, "sensor seeds per plant of tune's scenario set")
      ->check(CLI::Range(std::size_t{1}, std::size_t{64}))->capture_default_str();
  cmd->add_option("--noise-joins", a->noise_joins, "tune's --noise-joins")
      ->check(NotNegative())->check(CLI::Range(std::size_t{0}, std::size_t{1000}))->capture_default_str();
  AddIdentifyModelOptions(cmd, &a->dead_volumes, &a->phi_bound, &a->valve_lag_ms);  // identify's
  cmd->add_option("--seed", a->seed, "Monte Carlo seed")->check(NotNegative());
  cmd->add_option("--threads", a->threads,
                  "threads of every step (0: all cores; default: each step's own, 2 for identify and "
                  "synthesize, all cores for tune and validate)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--json", a->json,
                "print the verdict, each step's outcome, the files and the validation block as one "
                "JSON object; the steps' text goes to stderr");
  return {cmd, [a] { return RunPipeline(*a); }};
}

}  // namespace pneumo::apps
