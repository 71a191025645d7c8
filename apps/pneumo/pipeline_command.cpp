// pneumo pipeline: identify -> synthesize -> validate, with the files of formats.md between the
// steps, each step the very function its own command runs.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pneumo/model/json_io.hpp"
#include "stage_commands.hpp"

namespace pneumo::apps {
namespace {

struct PipelineArgs {
  std::vector<std::string> logs, flows, validate_on;
  std::string initial_path, output_dir, box_path, trajectory_path, spec_path;
  std::string domain{"tube"}, plant{"model"};
  std::size_t runs{1000};
  std::uint64_t seed{1};
  int threads{0};
};

void Step(const char* title) { std::printf("\n== %s\n", title); std::fflush(stdout); }

int RunPipeline(const PipelineArgs& a) {
  namespace fs = std::filesystem;
  fs::create_directories(a.output_dir);
  const std::string dir = a.output_dir;
  const std::string model_path = dir + "/model.json", box_path = dir + "/box.json",
                    gains_path = dir + "/gains.json";

  Step("identify");
  IdentifyArgs id;
  id.logs = a.logs;
  id.initial_path = a.initial_path;
  id.flows = a.flows;
  id.validate_on = a.validate_on;
  id.box_out = box_path;
  id.output = model_path;
  if (const int rc = RunIdentify(id); rc != 0) {
    std::printf("pipeline: identification failed; stopping (nothing after %s was written)\n",
                model_path.c_str());
    return rc;
  }

  Step("synthesize");
  SynthesizeArgs sy;
  sy.model_path = model_path;
  // The box the gains must hold over: the user's, else the one identified from the data.
  const std::string synthesis_box = a.box_path.empty() ? box_path : a.box_path;
  sy.box_path = synthesis_box;
  sy.trajectory_path = a.trajectory_path;
  sy.domain = a.domain;
  sy.output_path = gains_path;
  if (const int rc = RunSynthesize(sy); rc != 0) {
    std::printf("pipeline: no certified gains exist for %s over %s with this trajectory and "
                "domain; stopping after synthesis (wrote %s and %s)\n",
                model_path.c_str(), synthesis_box.c_str(), model_path.c_str(), box_path.c_str());
    return rc;
  }

  Step("validate");
  ValidateArgs va;
  va.gains_path = gains_path;
  va.plant = a.plant;
  // Over what the certificate proves (its box x box_fraction): a Monte Carlo outside the proof
  // would test the law's luck, not the synthesis. A fraction < 1 fails the pipeline below.
  va.box_path.clear();
  va.spec_path = a.spec_path;
  va.runs = a.runs;
  va.seed = a.seed;
  va.threads = a.threads;
  va.trajectory_path = a.trajectory_path;
  va.report_dir = dir + "/report";
  va.junit_path = dir + "/junit.xml";
  va.command_line = "pneumo pipeline (validate step)";
  const int validated = RunValidate(va);
  const double fraction = model::ReadGains(gains_path).certificate.value("box_fraction", 0.0);
  const int rc = validated != 0 ? validated : (fraction < 1.0 ? 1 : 0);
  std::printf("\npipeline: %s: model %s, box %s, gains %s (certificate and validation inside), "
              "report %s/report/report.md\n",
              rc == 0 ? "PASS" : "FAIL", model_path.c_str(), box_path.c_str(), gains_path.c_str(),
              dir.c_str());
  if (fraction < 1.0)
    std::printf("pipeline: the gains are certified and validated for %.3g of %s only: no gains "
                "meet eq. 18 over all of it; validate the rest with\n  pneumo validate %s --box %s "
                "--no-write\n",
                fraction, synthesis_box.c_str(), gains_path.c_str(), synthesis_box.c_str());
  return rc;
}

}  // namespace

Command AddPipelineCommand(CLI::App* app) {
  auto a = std::make_shared<PipelineArgs>();
  CLI::App* cmd = app->add_subcommand(
      "pipeline",
      "identify -> synthesize -> validate in one command. Writes DIR/model.json, DIR/box.json\n"
      "(identified), DIR/gains.json (certificate and validation inside), DIR/report/ and\n"
      "DIR/junit.xml. Exit 0 when the validated gains pass, 1 when a step finds no good answer.\n"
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
  cmd->add_option("--runs", a->runs, "random Monte Carlo runs (plus nominal and corners)");
  cmd->add_option("--seed", a->seed, "Monte Carlo seed");
  cmd->add_option("--threads", a->threads, "threads (0: all cores)");
  return {cmd, [a] { return RunPipeline(*a); }};
}

}  // namespace pneumo::apps
