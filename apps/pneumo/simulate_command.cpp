// pneumo simulate: one closed-loop run of a gains file on the model or the virtual rig.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "input_checks.hpp"
#include "metrics_output.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/model/validation_block.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/validate/closed_loop.hpp"

namespace pneumo::apps {
namespace {

struct SimulateArgs {
  std::string gains_path;
  std::string plant{"model"};
  std::optional<double> mass_kg;
  bool ideal_sensors{false};
  std::uint64_t seed{1};
  bool json{false};
  std::string log_path;
  std::string trajectory_path;
  std::string rig_path;
};

int RunSimulate(const SimulateArgs& args) {
  CheckOutputsApart({{args.gains_path, "the gains file being simulated"},
                     {args.trajectory_path, "the --trajectory file"},
                     {args.rig_path, "the --rig file"}},
                    {{args.log_path, "--log"}});
  const model::Gains gains = model::ReadGains(args.gains_path);
  // --trajectory, else the one the gains were validated on, else the paper's.
  const std::optional<model::ValidationBlock> validation = model::ValidationOf(gains, args.gains_path);
  const std::optional<model::Trajectory> validated =
      validation ? validation->trajectory : std::optional<model::Trajectory>();
  const model::Trajectory trajectory =
      !args.trajectory_path.empty() ? model::ReadTrajectory(args.trajectory_path)
      : validated                   ? *validated
                                    : model::PaperTrajectory(gains.model.geometry.stroke_m);
  if (validated && !args.trajectory_path.empty() && !model::SameSegments(trajectory, *validated))
    std::fprintf(stderr, "pneumo simulate: warning: %s is not the trajectory %s was validated on; "
                 "what its validation shows does not cover this run\n",
                 args.trajectory_path.c_str(), args.gains_path.c_str());
  const double Ts = gains.controller.sample_time_s;
  const std::string trajectory_name = !args.trajectory_path.empty() ? args.trajectory_path
                                      : validated ? args.gains_path + ": /validation/trajectory"
                                                             : std::string("the paper's trajectory");
  std::optional<rig::RigParams> rig_params;
  if (args.plant != "model")
    rig_params = args.rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(args.rig_path);
  CheckTrajectoryFits(trajectory, trajectory_name, gains.model, args.gains_path + "'s model",
                      rig_params ? &*rig_params : nullptr);
  if (!args.log_path.empty()) CheckOutput("--log", args.log_path);  // before the run

  std::unique_ptr<model::Plant> plant;
  model::Model plant_model = gains.model;
  if (args.plant == "model") {
    if (args.mass_kg) plant_model.mechanics.mass_kg = *args.mass_kg;
    model::ModelPlantOptions options = model::PlantOptionsOf(gains.model, Ts);
    options.sensors.ideal = args.ideal_sensors;
    options.seed = args.seed;
    plant = std::make_unique<model::ModelPlant>(plant_model, options);
  } else {
    rig::RigParams params = *rig_params;
    if (args.mass_kg) params.mass_kg = *args.mass_kg;
    params.sample_time_s = Ts;
    plant_model.mechanics.mass_kg = params.mass_kg;
    rig::VirtualRigOptions options;
    options.seed = args.seed;
    options.ideal_sensors = args.ideal_sensors;
    plant = std::make_unique<rig::VirtualRig>(params, options);
  }

  model::TwistingLaw law(gains);
  validate::ClosedLoopSimulator simulator(trajectory);
  validate::Trace trace;
  const validate::RunResult result =
      simulator.Run(plant.get(), &law, args.log_path.empty() ? nullptr : &trace);
  if (!args.log_path.empty()) model::WriteLog(args.log_path, validate::ToLog(trace, Ts, plant_model));

  nlohmann::json j = MetricsToJson(result.metrics);
  j["plant"] = args.plant;
  j["mass_kg"] = plant_model.mechanics.mass_kg;
  j["seed"] = args.seed;
  j["ideal_sensors"] = args.ideal_sensors;
  j["touched_end_stop"] = result.stopped_at_end_stop;
  if (args.json) {
    std::cout << j.dump() << "\n";
  } else {
    std::printf("plant %s, mass %.1f kg, %s sensors, seed %llu, %zu samples at %.4g s\n",
                args.plant.c_str(), plant_model.mechanics.mass_kg,
                args.ideal_sensors ? "ideal" : "noisy", static_cast<unsigned long long>(args.seed),
                result.metrics.samples, Ts);
    PrintMetrics(result.metrics);
    if (result.stopped_at_end_stop) std::printf("warning: the carriage touched an end stop\n");
  }
  return 0;
}

}  // namespace

Command AddSimulateCommand(CLI::App* app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app->add_subcommand(
      "simulate",
      "Run the law of a gains file in closed loop and print tracking metrics: on the trajectory\n"
      "its validation ran (else the paper's), or --trajectory. Example:\n  pneumo simulate data/gains_hand_tuned.json --plant rig --mass 17 --log run.csv");
  cmd->add_option("gains", args->gains_path, "pneumo.gains/1 file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--plant", args->plant, "model: the gains' nominal model; rig: the virtual rig")
      ->check(CLI::IsMember({"model", "rig"}));
  cmd->add_option("--mass", args->mass_kg, "moving mass of the plant [kg] (default: the model's / rig's)")->check(Positive())
      ->check(FiniteRange(0.0, 1e4));
  cmd->add_flag("--ideal-sensors", args->ideal_sensors, "exact state, no noise or quantization");
  cmd->add_option("--seed", args->seed, "seed of the sensor noise")->check(NotNegative());
  cmd->add_flag("--json", args->json, "print the metrics as one JSON object");
  cmd->add_option("--log", args->log_path, "write the run as pneumo.log/1 (with y_ref)");
  cmd->add_option("--trajectory", args->trajectory_path, "pneumo.trajectory/1 file (default: the one the gains were validated on, else the paper's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--rig", args->rig_path, "pneumo.rig/1 parameters for --plant rig")->check(CLI::ExistingFile);
  return {cmd, [args] { return RunSimulate(*args); }};
}

}  // namespace pneumo::apps
