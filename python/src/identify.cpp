// identify: the model fitted to rig logs with `pneumo identify`'s options and `--json`'s result;
// simulate_pressures: the fitted pressure equations along a log, for plotting a fit.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "arguments.hpp"
#include "bindings.hpp"
#include "csv_dicts.hpp"
#include "json_convert.hpp"
#include "threads.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/identify/report.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/json_io.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {


// A log as identify's CLI reads it: checked against the initial model's stroke and supply.
std::vector<identify::NamedLog> Logs(const py::list& items, const char* what, const model::Model& initial,
                                     const std::string& initial_name) {
  std::vector<identify::NamedLog> out;
  std::size_t index = 0;
  for (const auto& item : items) {
    const std::string name = NameOf(item, std::string(what) + "[" + std::to_string(index++) + "]");
    out.push_back({name, LogArg(item, name), IsPath(item) ? identify::Sha256OfFile(name) : std::string()});
    model::CheckPositionsWithinStroke(out.back().log, name, initial.geometry.stroke_m, initial_name);
    model::CheckPressuresWithinSupply(out.back().log, name, initial.supply_pressure_Pa, initial_name);
  }
  return out;
}

identify::DeadVolumes DeadVolumesOf(const std::string& mode) {
  if (mode == "free") return identify::DeadVolumes::kFree;
  if (mode == "fixed") return identify::DeadVolumes::kFixed;
  if (mode == "auto") return identify::DeadVolumes::kAuto;
  throw py::value_error("dead_volumes must be 'auto', 'free' or 'fixed', found '" + mode + "'");
}

py::dict Identify(const py::list& log_args, const py::object& initial_arg, const py::list& flow_args,
                  const py::list& validate_on, const std::string& dead_volumes, bool autodiff,
                  int flow_degree, double segment_length_s, int threads, const py::object& output,
                  const py::object& box_out, const py::object& plot) {
  CheckRange("flow_degree", flow_degree, 0, 5);
  CheckRange("segment_length_s", segment_length_s, 0.01, 100.0);
  CheckRange("threads", threads, 0, 256);
  if (log_args.empty()) throw py::value_error("logs: give at least one pneumo.log/1 log");
  // Every input and every output before the fit, as the CLI.
  const std::string initial_name = NameOf(initial_arg, "initial");
  const model::Model initial = ModelArg(initial_arg, "initial");
  const auto logs = Logs(log_args, "logs", initial, initial_name);
  const auto validation = Logs(validate_on, "validate_on", initial, initial_name);
  const std::string output_path = output.is_none() ? "" : PathOf(output);
  const std::string box_path = box_out.is_none() ? "" : PathOf(box_out);
  const std::string plot_dir = plot.is_none() ? "" : PathOf(plot);
  if (!output_path.empty()) model::CheckWritable(output_path);
  if (!box_path.empty()) model::CheckWritable(box_path);
  if (!plot_dir.empty()) model::CheckDirectoryWritable(plot_dir);
  std::vector<identify::NamedFlow> flows;
  std::size_t index = 0;
  for (const auto& item : flow_args) {
    const std::string name = NameOf(item, "flows[" + std::to_string(index++) + "]");
    identify::NamedFlow f{name, FlowArg(item, name), identify::FlowChamber::kBoth,
                          IsPath(item) ? identify::Sha256OfFile(name) : std::string()};
    f.chamber = identify::ChamberOfFlow(f.flow, name);
    flows.push_back(std::move(f));
  }
  identify::IdentifyOptions options;
  options.dead_volumes = DeadVolumesOf(dead_volumes);
  options.autodiff_segments = autodiff;
  options.flow_degree = flow_degree;
  options.segment_length_s = segment_length_s;
  options.num_threads = apps::ThreadsOrAllCores(threads);

  const std::string initial_sha256 = IsPath(initial_arg) ? identify::Sha256OfFile(initial_name) : std::string();
  identify::IdentifyResult result;
  std::vector<std::string> plots;
  {  // Nothing of Python in here.
    py::gil_scoped_release release;
    result = identify::Identify(logs, initial, flows, options, validation);
    result.model.provenance["inputs"].push_back(
        {{"role", "initial"}, {"name", initial_name},
         {"sha256", initial_sha256}});
    result.model.provenance["command"] = "pneumo identify (Python)";
    const bool fitted = result.status == identify::IdentifyStatus::kConverged ||
                        result.status == identify::IdentifyStatus::kNotConverged ||
                        result.status == identify::IdentifyStatus::kRankDeficient;
    if (fitted && !plot_dir.empty()) plots = identify::WritePlots(result, logs, flows, options, plot_dir);
    if (result.ok() && !output_path.empty()) {
      model::StagedWrites outputs;
      outputs.Add(output_path, model::ToJson(result.model).dump(2) + "\n");
      if (!box_path.empty()) outputs.Add(box_path, model::ToJson(result.box).dump(2) + "\n");
      outputs.Commit();
    } else if (result.ok() && !box_path.empty()) {
      model::WriteBox(box_path, result.box);
    }
  }
  // `pneumo identify --json`, and the identified model itself.
  nlohmann::json j = identify::ResultToJson(result);
  if (result.ok() && !output_path.empty()) j["model"] = output_path;
  if (result.ok() && !box_path.empty()) j["box_out"] = box_path;
  j["plots"] = plots;
  j["ok"] = result.ok();
  j["identified_model"] = model::ToJson(result.model);
  return ToPython(j);
}

py::dict SimulatePressures(const py::object& model_arg, const py::object& log_arg) {
  const model::Model m = ModelArg(model_arg, "model");
  const model::RigLog log = LogArg(log_arg, NameOf(log_arg, "log"));
  identify::PressureTrace trace;
  {
    py::gil_scoped_release release;
    trace = identify::SimulatePressures(m, log, identify::IdentifyOptions{});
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
  m.def("identify", &Identify, py::arg("logs"), py::kw_only(), py::arg("initial"),
        py::arg("flows") = py::list(), py::arg("validate_on") = py::list(), py::arg("dead_volumes") = "fixed",
        py::arg("autodiff") = false, py::arg("flow_degree") = 0, py::arg("segment_length_s") = 0.15,
        py::arg("threads") = 2, py::arg("output") = py::none(), py::arg("box_out") = py::none(),
        py::arg("plot") = py::none(),
        R"(Fits the actuator model (eq. 1-4) to rig logs, as `pneumo identify` does.

logs, validate_on: pneumo.log/1 paths or log dicts (held-out logs for validate_on); initial: the
pneumo.model/1 whose geometry, gas and supply are taken as measured (path or dict); flows:
pneumo.flow/1 flow-bench data; the other keywords are the CLI's flags (--dead-volumes, --autodiff,
--flow-degree, --segment-length, --threads, -o, --box-out, --plot) with its defaults. Files are
written only when asked (output=, box_out=, plot=) and only when the fit converged.

Returns `pneumo identify --json`'s dict (status, message, fit, box; model/box_out: the paths
written; plots) with "ok" (the CLI's exit 0) and "identified_model" (the pneumo.model/1 dict).
A fit that fails is a result (ok False), not an exception.)");
  m.def("simulate_pressures", &SimulatePressures, py::arg("model"), py::arg("log"),
        R"(The pressure equations of a model driven by a log's u, y and v (what identify's plots
show): dict of NumPy arrays t_s, p_P_Pa, p_N_Pa (measured), p_P_model_Pa, p_N_model_Pa.)");
}

}  // namespace pneumo::python
