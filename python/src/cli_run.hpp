// One of the CLI's stage functions (apps/pneumo/stage_commands.hpp) run for Python: the same code
// as the command, its `--json` document captured from std::cout and parsed.
#pragma once

#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "arguments.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::python {

struct CliResult {
  nlohmann::json json;
  int exit_code{0};
};

// `run` with args.json set, the GIL released. A command that prints no document (it refused
// its result, saying why on stderr) raises RuntimeError.
template <class Args>
CliResult RunCli(int (*run)(const Args&), Args args, const std::string& command) {
  args.json = true;
  std::string printed;
  CliResult out;
  {
    pybind11::gil_scoped_release release;
    CaptureStdout capture;
    out.exit_code = run(args);
    printed = capture.text();
  }
  if (printed.find_first_not_of(" \n") == std::string::npos)
    throw std::runtime_error(command + ": no result (exit " + std::to_string(out.exit_code) +
                             "; the reason is on stderr)");
  out.json = model::ParseJson(printed, command + " --json");
  return out;
}

}  // namespace pneumo::python
