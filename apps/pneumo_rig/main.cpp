// `pneumo-rig`: the virtual bench. Records tracking logs and flow-bench sweeps and writes the
// rig's datasheet model. Each subcommand lives in its own file and registers itself here;
// errors a user can cause become one line "pneumo-rig: ..." on stderr and exit code 2.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "pneumo/model/atomic_file.hpp"

namespace pneumo::rig_cli {
// Each adds its subcommand to `app`, with a callback that runs it (and throws on a user error).
// Defined in record_command.cpp, flow_command.cpp, nominal_model_command.cpp,
// defaults_command.cpp.
void AddRecordCommand(CLI::App* app);
void AddFlowCommand(CLI::App* app);
void AddNominalModelCommand(CLI::App* app);
void AddDefaultsCommand(CLI::App* app);
void AddServeCommand(CLI::App* app);  // serve_command.cpp (runtime issue)
}  // namespace pneumo::rig_cli

int main(int argc, char** argv) {
  // A Ctrl-C or a kill while an output is being written leaves no temporary file behind
  // (serve installs its own handlers: it stops its session cleanly and writes nothing).
  pneumo::model::RemoveTemporaryFilesOnSignals();
  CLI::App app{"pneumo-rig " PNEUMO_VERSION
               ": the virtual electropneumatic bench (ISO 6358 valves with spool lag and\n"
               "leakage, Stribeck friction that sticks, end stops, 16-bit sensors).\n"
               "Run 'pneumo-rig COMMAND --help' for each command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(PNEUMO_VERSION));
  pneumo::rig_cli::AddRecordCommand(&app);
  pneumo::rig_cli::AddFlowCommand(&app);
  pneumo::rig_cli::AddNominalModelCommand(&app);
  pneumo::rig_cli::AddDefaultsCommand(&app);
  pneumo::rig_cli::AddServeCommand(&app);
  try {
    app.parse(argc, argv);  // runs the chosen subcommand's callback
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "pneumo-rig: " << e.what() << " (see pneumo-rig --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pneumo-rig: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
