// `pneumo`: from rig logs to certified, validated gains. Errors a user can cause become one line
// on stderr and exit code 2.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "process_group.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/model/atomic_file.hpp"

int main(int argc, char** argv) {
  pneumo::apps::ProcessGroup group(&argc, &argv);  // MPI ranks under mpirun, else this process
  pneumo::identify::InitSolverLogging(argv[0]);
  pneumo::identify::KeepSolverMemory();  // identify's solves: no page faults on each Jacobian
  // A Ctrl-C or a kill while an output is being written leaves no temporary file behind.
  pneumo::model::RemoveTemporaryFilesOnSignals();
  CLI::App app{"pneumo " PNEUMO_VERSION
               ": second-order sliding-mode control of an electropneumatic axis\n"
               "(Laghrouche, Smaoui, Brun, Plestan). Run 'pneumo COMMAND --help' for each command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(PNEUMO_VERSION));
  // Every option's default in every --help (the subcommands inherit it).
  app.option_defaults()->always_capture_default();
  const std::vector<pneumo::apps::Command> commands = {
      pneumo::apps::AddSimulateCommand(&app),
      pneumo::apps::AddIdentifyCommand(&app),
      pneumo::apps::AddSynthesizeCommand(&app),
      pneumo::apps::AddCheckGainsCommand(&app),
      pneumo::apps::AddTuneCommand(&app),
      pneumo::apps::AddValidateCommand(&app),
      pneumo::apps::AddPipelineCommand(&app),
      pneumo::apps::AddKeygenCommand(&app),
      pneumo::apps::AddSignCommand(&app),
      pneumo::apps::AddVerifyCommand(&app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "pneumo: " << e.what() << " (see pneumo --help)\n";
    return 2;
  }
  try {
    for (const auto& command : commands)
      if (command.subcommand->parsed()) {
        group.RequireDistributable(command.subcommand->get_name());
        return command.run();
      }
  } catch (const std::exception& e) {
    return group.Fail(e.what(), 2);
  }
  return 2;
}
