// validate: `pneumo validate` itself (apps/pneumo/validate_command.cpp's RunValidate, which
// chooses the box and trajectory, runs the Monte Carlo, writes the block back and builds the
// `--json` document) on files: dict arguments are written to a temporary directory first.
#include <string>

#include <pybind11/stl.h>

#include "arguments.hpp"
#include "bindings.hpp"
#include "cli_run.hpp"
#include "json_convert.hpp"
#include "stage_commands.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {

py::dict Validate(const py::object& gains_arg, const std::string& plant, const py::object& box_arg,
                  const py::object& spec_arg, std::size_t runs, std::uint64_t seed, int threads,
                  const std::string& sampling, std::size_t falsify, const py::object& trajectory_arg,
                  const py::object& rig_arg, bool no_write, const py::object& report, const py::object& junit) {
  // The CLI's option checks (validate_command.cpp, AddValidateCommand).
  if (plant != "model" && plant != "rig") throw py::value_error("plant must be 'model' or 'rig'");
  if (sampling != "lhs" && sampling != "uniform") throw py::value_error("sampling must be 'lhs' or 'uniform'");
  CheckRange("runs", static_cast<double>(runs), 0, 1e7);
  CheckRange("threads", threads, 0, 256);
  CheckRange("falsify", static_cast<double>(falsify), 0, 1e8);
  const TempDir dir;
  apps::ValidateArgs a;
  a.gains_path = FileArg(gains_arg, "gains", FileKind::kGains, dir, "gains.json");
  if (!box_arg.is_none()) a.box_path = FileArg(box_arg, "box", FileKind::kBox, dir, "box.json");
  if (!spec_arg.is_none()) a.spec_path = FileArg(spec_arg, "spec", FileKind::kSpec, dir, "spec.json");
  if (!trajectory_arg.is_none())
    a.trajectory_path = FileArg(trajectory_arg, "trajectory", FileKind::kTrajectory, dir, "trajectory.json");
  if (!rig_arg.is_none()) a.rig_path = FileArg(rig_arg, "rig", FileKind::kRig, dir, "rig.json");
  a.plant = plant;
  a.runs = runs;
  a.seed = seed;
  a.threads = threads;
  a.sampling = sampling;
  a.falsify = falsify;
  a.no_write = no_write || !IsPath(gains_arg);  // a dict has no file to write the block into
  if (!report.is_none()) a.report_dir = PathOf(report);
  if (!junit.is_none()) a.junit_path = PathOf(junit);
  a.command_line = apps::ValidateCommandLine(a);
  return ToPython(RunCli(&apps::RunValidate, a, "pneumo validate").json);
}

}  // namespace

void RegisterValidate(py::module_& m) {
  const apps::ValidateArgs d;  // the CLI's defaults
  m.def("validate", &Validate, py::arg("gains"), py::kw_only(), py::arg("plant") = d.plant,
        py::arg("box") = py::none(), py::arg("spec") = py::none(), py::arg("runs") = d.runs,
        py::arg("seed") = d.seed, py::arg("threads") = d.threads, py::arg("sampling") = d.sampling,
        py::arg("falsify") = d.falsify, py::arg("trajectory") = py::none(),
        py::arg("rig") = py::none(), py::arg("no_write") = d.no_write,
        py::arg("report") = py::none(), py::arg("junit") = py::none(),
        R"(Monte Carlo of a gains file over the uncertainty box with a verdict from a spec:
`pneumo validate` itself, its flags as keywords with its defaults (threads 0: all cores; box
default the validation block's, else the certificate's x box_fraction, else Table I). As the
CLI, the block is written back into a gains *file* unless no_write=True (a dict is left as it
is: wrote_validation_block False). Its text goes to stderr, as with --json.

Returns the dict `pneumo validate --json` prints: gains, passed, runs, failures,
failure_probability_upper, wrote_validation_block, junit, report (paths or None) and
"validation", the block (validate/validation_json.hpp) as written into the gains file.)");
}

}  // namespace pneumo::python
