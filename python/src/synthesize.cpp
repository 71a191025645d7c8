// synthesize and check_gains: `pneumo synthesize` and `pneumo check-gains` themselves
// (apps/pneumo/{synthesize,check_gains}_command.cpp's RunSynthesize and RunCheckGains, which
// choose the box, domain and trajectory and build the `--json` document) on files: dict
// arguments are written to a temporary directory first.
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

void CheckMember(const char* name, const std::string& value, const char* a, const char* b) {
  if (value != a && value != b)
    throw py::value_error(std::string(name) + " must be '" + a + "' or '" + b + "', found '" + value + "'");
}

py::dict Synthesize(const py::object& model_arg, const py::object& box_arg, const py::object& trajectory_arg,
                    const std::string& domain, const std::string& solver, const std::string& objective,
                    double u_max_V, double sample_time_s, double margin, double gap,
                    double pressure_margin_Pa, int threads, const py::object& output, bool verbose) {
  // The CLI's option checks (synthesize_command.cpp, AddSynthesizeCommand).
  CheckMember("domain", domain, "paper", "tube");
  CheckMember("solver", solver, "nlopt", "ipopt");
  CheckMember("objective", objective, "accuracy", "effort");
  CheckRange("u_max_V", u_max_V, 1e-3, 1000.0);
  CheckRange("sample_time_s", sample_time_s, 1e-4, 1.0);
  CheckRange("margin", margin, 0.0, 1e3);
  CheckRange("gap", gap, 1e-6, 0.5);
  CheckRange("pressure_margin_Pa", pressure_margin_Pa, 0.0, 1e7);
  CheckRange("threads", threads, 0, 256);
  const TempDir dir;
  apps::SynthesizeArgs a;
  a.model_path = FileArg(model_arg, "model", FileKind::kModel, dir, "model.json");
  if (!box_arg.is_none()) a.box_path = FileArg(box_arg, "box", FileKind::kBox, dir, "box.json");
  if (!trajectory_arg.is_none())
    a.trajectory_path = FileArg(trajectory_arg, "trajectory", FileKind::kTrajectory, dir, "trajectory.json");
  a.output_path = output.is_none() ? dir.File("gains.json") : PathOf(output);
  a.domain = domain;
  a.solver = solver;
  a.objective = objective;
  a.u_max_V = u_max_V;
  a.sample_time_s = sample_time_s;
  a.margin = margin;
  a.gap = gap;
  a.pressure_margin_Pa = pressure_margin_Pa;
  a.threads = threads;
  a.progress = verbose;
  CliResult r = RunCli(&apps::RunSynthesize, a, "pneumo synthesize");
  if (output.is_none()) r.json.erase("output");  // a temporary file, gone
  return ToPython(r.json);
}

py::dict CheckGains(const py::object& gains_arg, const py::object& box_arg, const std::string& domain,
                    int threads) {
  CheckRange("threads", threads, 0, 256);
  CheckMember("domain", domain, "paper", "tube");
  const TempDir dir;
  apps::CheckGainsArgs a;
  a.gains_path = FileArg(gains_arg, "gains", FileKind::kGains, dir, "gains.json");
  if (!box_arg.is_none()) a.box_path = FileArg(box_arg, "box", FileKind::kBox, dir, "box.json");
  a.domain = domain;
  a.threads = threads;
  return ToPython(RunCli(&apps::RunCheckGains, a, "pneumo check-gains").json);
}

}  // namespace

void RegisterSynthesize(py::module_& m) {
  const apps::SynthesizeArgs s;  // the CLI's defaults
  m.def("synthesize", &Synthesize, py::arg("model"), py::kw_only(), py::arg("box") = py::none(),
        py::arg("trajectory") = py::none(), py::arg("domain") = s.domain,
        py::arg("solver") = s.solver, py::arg("objective") = s.objective,
        py::arg("u_max_V") = s.u_max_V, py::arg("sample_time_s") = s.sample_time_s,
        py::arg("margin") = s.margin, py::arg("gap") = s.gap,
        py::arg("pressure_margin_Pa") = s.pressure_margin_Pa, py::arg("threads") = s.threads,
        py::arg("output") = py::none(), py::arg("verbose") = false,
        R"(Certified C, K_m, K_M over a domain and a box, then gains meeting eq. 18: `pneumo
synthesize` itself, its flags as keywords with its defaults (box default Table I, trajectory
default the paper's; output: the gains file, -o; verbose: the progress lines on stderr).

Returns the dict `pneumo synthesize --json` prints (found, full_box_feasible, box_fraction,
message; when found: output, controller, certificate, solver). Without output= the gains go to a
temporary file, and "output" is left out.)");
  const apps::CheckGainsArgs c;
  m.def("check_gains", &CheckGains, py::arg("gains"), py::kw_only(), py::arg("box") = py::none(),
        py::arg("domain") = c.domain, py::arg("threads") = c.threads,
        R"(Recomputes the certified bounds of a gains file (path or dict): `pneumo check-gains`
itself (box: --box, else the certificate's, else Table I; domain: the certificate's, else this
one around the validated trajectory).

Returns the dict `pneumo check-gains --json` prints: the certificate block with "holds" and
"binds". Blocks that no longer bind the gains are named on stderr, as the CLI.)");
}

}  // namespace pneumo::python
