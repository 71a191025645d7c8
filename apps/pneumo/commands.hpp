// The subcommands of `pneumo`. Each registers itself on the app and returns its subcommand and
// the function that runs it, which returns the process exit code.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace pneumo::apps {

struct Command {
  CLI::App* subcommand;
  std::function<int()> run;
};

Command AddSimulateCommand(CLI::App* app);
Command AddIdentifyCommand(CLI::App* app);
Command AddSynthesizeCommand(CLI::App* app);
Command AddCheckGainsCommand(CLI::App* app);
Command AddValidateCommand(CLI::App* app);
Command AddPipelineCommand(CLI::App* app);
Command AddTuneCommand(CLI::App* app);
Command AddKeygenCommand(CLI::App* app);
Command AddSignCommand(CLI::App* app);
Command AddVerifyCommand(CLI::App* app);

// identify's model options, defined once for identify and the pipeline: --dead-volumes,
// --phi-bound, --valve-lag-ms. Returns --dead-volumes (identify's --free-dead-volumes excludes it).
CLI::Option* AddIdentifyModelOptions(CLI::App* cmd, std::string* dead_volumes, std::string* phi_bound,
                                     std::string* valve_lag_ms);

}  // namespace pneumo::apps
