// tune: `pneumo tune` itself (apps/pneumo/tune_command.cpp's RunTune, which builds the gains
// file's tuning block and the `--json` output), on files: dict arguments are written to a
// temporary directory first, and the JSON it prints is captured.
#include <string>

#include <pybind11/stl.h>

#include "arguments.hpp"
#include "bindings.hpp"
#include "cli_run.hpp"
#include "json_convert.hpp"
#include "stage_commands.hpp"
#include "pneumo/model/json_io.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {

py::dict Tune(const py::object& model_arg, const py::object& box_arg, const py::object& trajectory,
              const py::object& spec, const std::string& plant, const py::object& rig,
              const std::string& mass_range, const py::object& start, const py::object& budget, const py::object& noise_draws,
              const py::object& noise_joins, const py::object& runs,
              std::uint64_t seed, int threads, const std::string& domain, double sample_time_s,
              double u_max_V, const py::object& output) {
  if (plant != "model" && plant != "rig") throw py::value_error("plant must be 'model' or 'rig'");
  if (domain != "paper" && domain != "tube") throw py::value_error("domain must be 'paper' or 'tube'");
  const std::size_t budget_n = CountArg(budget, "budget", 1, 1e8);
  const std::size_t draws_n = CountArg(noise_draws, "noise_draws", 1, 64);
  const std::size_t joins_n = CountArg(noise_joins, "noise_joins", 0, 1000);
  const std::size_t runs_n = CountArg(runs, "runs", 1, 1e7);
  CheckRange("threads", threads, 0, 256);
  CheckRange("sample_time_s", sample_time_s, 1e-4, 0.1);
  CheckRange("u_max_V", u_max_V, 0.1, 100.0);
  const TempDir dir;
  apps::TuneArgs a;
  a.model_path = FileArg(model_arg, "model", FileKind::kModel, dir, "model.json");
  a.box_path = FileArg(box_arg, "box", FileKind::kBox, dir, "box.json");
  if (!trajectory.is_none()) a.trajectory_path = FileArg(trajectory, "trajectory", FileKind::kTrajectory, dir, "trajectory.json");
  if (!spec.is_none()) a.spec_path = FileArg(spec, "spec", FileKind::kSpec, dir, "spec.json");
  if (!rig.is_none()) a.rig_path = FileArg(rig, "rig", FileKind::kRig, dir, "rig.json");
  if (!start.is_none()) a.start_path = FileArg(start, "start", FileKind::kGains, dir, "start.json");
  a.output_path = output.is_none() ? dir.File("gains.json") : PathOf(output);
  a.plant = plant;
  a.domain = domain;
  a.mass_range = mass_range;
  a.budget = budget_n;
  a.noise_draws = draws_n;
  a.noise_joins = joins_n;
  a.runs = runs_n;
  a.seed = seed;
  a.threads = threads;
  a.sample_time_s = sample_time_s;
  a.u_max_V = u_max_V;
  a.command_line = apps::TuneCommandLine(a);
  CliResult r = RunCli(&apps::RunTune, a, "pneumo tune");
  nlohmann::json& j = r.json;
  if (output.is_none()) j.erase("output");
  j["ok"] = r.exit_code == 0;
  j["gains"] = model::ToJson(model::ReadGains(a.output_path));
  return ToPython(j);
}

}  // namespace

void RegisterTune(py::module_& m) {
  const apps::TuneArgs d;  // the CLI's defaults
  m.def("tune", &Tune, py::arg("model"), py::kw_only(), py::arg("box"),
        py::arg("trajectory") = py::none(), py::arg("spec") = py::none(),
        py::arg("plant") = d.plant, py::arg("rig") = py::none(),
        py::arg("mass_range") = d.mass_range, py::arg("start") = py::none(),
        py::arg("budget") = d.budget, py::arg("noise_draws") = d.noise_draws,
        py::arg("noise_joins") = d.noise_joins, py::arg("runs") = d.runs, py::arg("seed") = d.seed,
        py::arg("threads") = d.threads, py::arg("domain") = d.domain,
        py::arg("sample_time_s") = d.sample_time_s, py::arg("u_max_V") = d.u_max_V,
        py::arg("output") = py::none(),
        R"(Gains chosen by robust closed-loop simulation, then their proof and the full validation:
`pneumo tune` itself, its flags as keywords with its defaults (mass_range "LO:HI" in kg; threads
0: all cores). Files or dicts for model, box, trajectory, spec, rig and start. Progress goes to
stderr as the CLI's. output: where the gains file goes (default: nowhere but the result).

Returns `pneumo tune --json`'s dict (controller, objective, proven_box_fraction, proof_holds,
validation_passed, validation_runs, validation_failures, tuning), "ok" (the CLI's exit 0: the
validation passed) and "gains" (the pneumo.gains/1 dict written).)");
}

}  // namespace pneumo::python
