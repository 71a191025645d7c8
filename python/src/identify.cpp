// identify: `pneumo identify` itself (apps/pneumo/identify_command.cpp's RunIdentify, which
// reads and checks the inputs, fits, writes the model and builds the `--json` document) on files:
// dict arguments are written to a temporary directory first.
// simulate_pressures: the fitted pressure equations along a log, for plotting a fit.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "arguments.hpp"
#include "bindings.hpp"
#include "cli_run.hpp"
#include "csv_dicts.hpp"
#include "json_convert.hpp"
#include "stage_commands.hpp"
#include "pneumo/identify/identify.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {

// Paths for a list of logs or flows (dicts written to `dir` as WHAT[i].csv).
std::vector<std::string> CsvFiles(const py::list& items, const std::string& what, FileKind kind,
                                  const TempDir& dir) {
  std::vector<std::string> out;
  for (const auto& item : items) {
    const std::string name = what + "[" + std::to_string(out.size()) + "]";
    out.push_back(FileArg(item, name, kind, dir, name + ".csv"));
  }
  return out;
}

py::dict Identify(const py::list& log_args, const py::object& initial_arg, const py::list& flow_args,
                  const py::list& validate_on, const std::string& dead_volumes, bool autodiff,
                  int flow_degree, double segment_length_s, int threads, const py::object& trajectory,
                  const py::object& operating_gains, bool no_coverage, const py::object& output,
                  const py::object& box_out, const py::object& plot,
                  const py::object& valve_lag_ms, const std::string& phi_bound) {
  // The CLI's option checks (identify_command.cpp, AddIdentifyCommand). A bool is an int to
  // Python: refused, or True would be a 1 ms lag.
  if (py::isinstance<py::bool_>(valve_lag_ms) ||
      !(py::isinstance<py::str>(valve_lag_ms) || py::isinstance<py::int_>(valve_lag_ms) ||
        py::isinstance<py::float_>(valve_lag_ms)))
    throw py::type_error("valve_lag_ms: a lag in ms, 'auto' or 'fit', found " +
                         py::repr(valve_lag_ms).cast<std::string>());
  std::string lag = py::isinstance<py::str>(valve_lag_ms)
                        ? valve_lag_ms.cast<std::string>()
                        : std::to_string(valve_lag_ms.cast<double>());
  try {
    identify::IdentifyOptions unused;
    apps::SetValveLag(lag, &unused);
  } catch (const std::exception& e) {
    throw py::value_error("valve_lag_ms: " + std::string(e.what()));
  }
  if (dead_volumes != "auto" && dead_volumes != "free" && dead_volumes != "fixed")
    throw py::value_error("dead_volumes must be 'auto', 'free' or 'fixed', found '" + dead_volumes + "'");
  if (phi_bound != "relative" && phi_bound != "absolute")
    throw py::value_error("phi_bound must be 'relative' or 'absolute', found '" + phi_bound + "'");
  CheckRange("flow_degree", flow_degree, 0, 5);
  CheckRange("segment_length_s", segment_length_s, 0.01, 100.0);
  CheckRange("threads", threads, 0, 256);
  if (log_args.empty()) throw py::value_error("logs: give at least one pneumo.log/1 log");
  const TempDir dir;
  apps::IdentifyArgs a;
  a.initial_path = FileArg(initial_arg, "initial", FileKind::kModel, dir, "initial.json");
  a.logs = CsvFiles(log_args, "logs", FileKind::kLog, dir);
  a.flows = CsvFiles(flow_args, "flows", FileKind::kFlow, dir);
  a.validate_on = CsvFiles(validate_on, "validate_on", FileKind::kLog, dir);
  if (!trajectory.is_none())
    a.trajectory_path = FileArg(trajectory, "trajectory", FileKind::kTrajectory, dir, "trajectory.json");
  if (!operating_gains.is_none())
    a.operating_gains_path =
        FileArg(operating_gains, "operating_gains", FileKind::kGains, dir, "operating_gains.json");
  a.no_coverage = no_coverage;
  a.dead_volumes = dead_volumes;
  a.phi_bound = phi_bound;
  a.valve_lag_ms = lag;
  a.autodiff = autodiff;
  a.flow_degree = flow_degree;
  a.segment_length_s = segment_length_s;
  a.threads = threads;
  a.output = output.is_none() ? dir.File("model.json") : PathOf(output);
  if (!box_out.is_none()) a.box_out = PathOf(box_out);
  if (!plot.is_none()) a.plot_dir = PathOf(plot);
  CliResult r = RunCli(&apps::RunIdentify, a, "pneumo identify");
  if (output.is_none()) r.json.erase("model");  // a temporary file, gone
  return ToPython(r.json);
}

py::dict SimulatePressures(const py::object& model_arg, const py::object& log_arg) {
  const model::Model m = ModelArg(model_arg, "model");
  const model::RigLog log = LogArg(log_arg, NameOf(log_arg, "log"));
  identify::PressureTrace trace;
  // u through the valve lag the model was fitted with (fit.valve_lag), as identify's plots.
  identify::IdentifyOptions options;
  if (m.fit.is_object() && m.fit.contains("valve_lag") && m.fit["valve_lag"].contains("lag_s") &&
      m.fit["valve_lag"]["lag_s"].is_number()) {
    const double lag_s = m.fit["valve_lag"]["lag_s"].get<double>();
    if (lag_s >= 0.0 && lag_s <= 0.1) options.valve_lag_s = lag_s;
  }
  {
    py::gil_scoped_release release;
    trace = identify::SimulatePressures(m, log, options);
  }
  py::dict out;
  out["t_s"] = Array(trace.t_s);
  out["p_P_Pa"] = Array(trace.p_P_Pa);
  out["p_N_Pa"] = Array(trace.p_N_Pa);
  out["p_P_model_Pa"] = Array(trace.p_P_model_Pa);
  out["p_N_model_Pa"] = Array(trace.p_N_model_Pa);
  return out;
}

}  // namespace

void RegisterIdentify(py::module_& m) {
  const apps::IdentifyArgs d;  // the CLI's defaults
  m.def("identify", &Identify, py::arg("logs"), py::kw_only(), py::arg("initial"),
        py::arg("flows") = py::list(), py::arg("validate_on") = py::list(),
        py::arg("dead_volumes") = d.dead_volumes, py::arg("autodiff") = d.autodiff,
        py::arg("flow_degree") = d.flow_degree, py::arg("segment_length_s") = d.segment_length_s,
        py::arg("threads") = d.threads, py::arg("trajectory") = py::none(),
        py::arg("operating_gains") = py::none(), py::arg("no_coverage") = d.no_coverage,
        py::arg("output") = py::none(), py::arg("box_out") = py::none(),
        py::arg("plot") = py::none(), py::arg("valve_lag_ms") = 0.0,
        py::arg("phi_bound") = d.phi_bound,
        R"(Fits the actuator model (eq. 1-4) to rig logs: `pneumo identify` itself.

logs, validate_on: pneumo.log/1 paths or log dicts (held-out logs for validate_on); initial: the
pneumo.model/1 whose geometry, gas and supply are taken as measured (path or dict); flows:
pneumo.flow/1 flow-bench data; valve_lag_ms: the valves' spool lag in ms, "auto" to estimate
it by a scan of fits or "fit" to fit it with the model (--valve-lag-ms); the other keywords are the CLI's flags (--dead-volumes, --phi-bound, --autodiff,
--flow-degree, --segment-length, --threads, --trajectory, --operating-gains, --no-coverage, -o,
--box-out, --plot) with its defaults. A dict is written to a temporary file first, whose path
names it in the result. Files are written only when the fit converged.

Returns the dict `pneumo identify --json` prints (status, message, fit, box; model and box_out:
the files written; plots). Without output= the model goes to a temporary file, and "model" is
left out. A fit that fails is a result (status), not an exception; a fitted model that breaks
pneumo.model/1 where no data reach (the CLI writes nothing and prints no JSON) raises
RuntimeError, the reason on stderr.)");
  m.def("simulate_pressures", &SimulatePressures, py::arg("model"), py::arg("log"),
        R"(The pressure equations of a model driven by a log's u, y and v (what identify's plots
show, u through the model's fit.valve_lag when it has one): dict of NumPy arrays t_s, p_P_Pa, p_N_Pa (measured), p_P_model_Pa, p_N_model_Pa.)");
}

}  // namespace pneumo::python
