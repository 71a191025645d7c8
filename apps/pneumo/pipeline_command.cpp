// pneumo pipeline: identify -> synthesize -> tune -> validate, with the files of formats.md between
// the steps, each step the very function its own command runs.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "input_checks.hpp"
#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/json_io.hpp"
#include "stage_commands.hpp"
#include "verdicts.hpp"
#include "pneumo/tune/envelope.hpp"
#include "pneumo/validate/spec.hpp"

namespace pneumo::apps {
namespace {

struct PipelineArgs {
  std::vector<std::string> logs, flows, validate_on;
  std::string initial_path, output_dir, box_path, trajectory_path, spec_path;
  std::string domain{"tube"}, plant{"model"}, mass_range;
  std::size_t runs{1000}, budget{60000};
  std::uint64_t seed{1};
  int threads{0};
};

void Step(const char* title) { std::printf("\n== %s\n", title); std::fflush(stdout); }

int RunPipeline(const PipelineArgs& a) {
  namespace fs = std::filesystem;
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

  Step("identify");
  IdentifyArgs id;
  id.logs = a.logs;
  id.initial_path = a.initial_path;
  id.flows = a.flows;
  id.validate_on = a.validate_on;
  id.trajectory_path = a.trajectory_path;  // the coverage report's operating trajectory
  id.box_out = box_path;
  id.output = model_path;
  if (const int rc = RunIdentify(id); rc != 0) {
    std::printf("pipeline: identification failed; stopping (nothing after %s was written)\n",
                model_path.c_str());
    return rc;
  }
  // The box the gains must hold over: the user's, else the one identified from the data.
  const std::string whole_box = a.box_path.empty() ? box_path : a.box_path;

  Step("synthesize (the certificate: gains that eq. 18 proves, for the largest box fraction)");
  SynthesizeArgs sy;
  sy.model_path = model_path;
  sy.box_path = whole_box;
  sy.trajectory_path = a.trajectory_path;
  sy.domain = a.domain;
  sy.output_path = certified_path;
  const bool certified = RunSynthesize(sy) == 0;
  if (!certified)
    std::printf("pipeline: no certified gains; tuning starts from nothing\n");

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
  tu.runs = a.runs;
  tu.seed = a.seed;
  tu.threads = a.threads;
  tu.output_path = gains_path;
  tu.command_line = "pneumo pipeline (tune step: pneumo tune " + model_path + " --box " + whole_box +
                    (a.trajectory_path.empty() ? "" : " --trajectory " + a.trajectory_path) +
                    (a.mass_range.empty() ? "" : " --mass-range " + a.mass_range) + ")";
  (void)RunTune(tu);

  // The validation's box as a file, so that the report can be regenerated: the whole box with
  // the envelope (the gains' model holds the re-centred nominal mass).
  const model::Gains tuned = model::ReadGains(gains_path);
  model::WriteBox(envelope_path, model::BoxFromJson(tuned.tuning.at("envelope").at("box"), gains_path,
                                                    "/tuning/envelope/box"));

  Step("validate (over the whole box and the envelope)");
  ValidateArgs va;
  va.gains_path = gains_path;
  va.plant = a.plant;
  va.box_path = envelope_path;
  va.spec_path = a.spec_path;
  va.runs = a.runs;
  va.seed = a.seed;
  va.threads = a.threads;
  va.trajectory_path = a.trajectory_path;
  va.report_dir = dir + "/report";
  va.junit_path = dir + "/junit.xml";
  va.command_line = "pneumo pipeline (validate step)";
  const int rc = RunValidate(va);
  const model::Gains gains = model::ReadGains(gains_path);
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
  return rc;
}

}  // namespace

Command AddPipelineCommand(CLI::App* app) {
  auto a = std::make_shared<PipelineArgs>();
  CLI::App* cmd = app->add_subcommand(
      "pipeline",
      "identify -> synthesize -> tune -> validate in one command. Writes DIR/model.json, DIR/box.json\n"
      "(identified), DIR/certified_gains.json (synthesize), DIR/gains.json (tuned: certificate,\n"
      "validation and tuning inside), DIR/envelope_box.json, DIR/report/ and DIR/junit.xml.\n"
      "Exit 0 when the tuned gains pass validation over the whole box (and --mass-range), 1 if not.\n"
      "Example:\n  pneumo pipeline data/logs/tracking_17kg.csv data/logs/tracking_27kg.csv \\\n"
      "      --initial data/nominal_model.json --flow data/flow_bench_P.csv data/flow_bench_N.csv \\\n"
      "      --validate-on data/logs/tracking_47kg_validation.csv -o out/pipeline");
  cmd->add_option("logs", a->logs, "pneumo.log/1 identification logs")->required()->check(CLI::ExistingFile);
  cmd->add_option("--initial", a->initial_path, "pneumo.model/1: geometry, gas, supply (measured) and first guesses")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--flow", a->flows, "pneumo.flow/1 flow-bench files")->check(CLI::ExistingFile);
  cmd->add_option("--validate-on", a->validate_on, "held-out logs")->check(CLI::ExistingFile);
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
  cmd->add_option("--seed", a->seed, "Monte Carlo seed")->check(NotNegative());
  cmd->add_option("--threads", a->threads, "threads (0: all cores)")->check(CLI::Range(0, 256));
  return {cmd, [a] { return RunPipeline(*a); }};
}

}  // namespace pneumo::apps
