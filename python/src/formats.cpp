// read_* and write_* for every format of formats.md (and pneumo's own trajectory, spec and rig
// files): JSON files as dicts, the CSV files as dicts of NumPy arrays. Reading checks as the
// CLI does; writing checks the dict with the same reader first, then writes atomically.
#include <string>

#include "arguments.hpp"
#include "bindings.hpp"
#include "csv_dicts.hpp"
#include "json_convert.hpp"
#include "pneumo/model/json_io.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {

// One JSON format: the reader's checks on read, and on write before anything is written.
template <typename Read, typename Check, typename Write>
void JsonFormat(py::module_& m, const char* kind, const char* schema, Read read, Check check, Write write) {
  m.def(("read_" + std::string(kind)).c_str(),
        [read](const py::object& path) { return ToPython(read(PathOf(path))); }, py::arg("path"),
        (std::string("Reads a ") + schema + " file into a dict (FormatError naming the file and the "
         "JSON path when it is malformed).").c_str());
  m.def(("write_" + std::string(kind)).c_str(),
        [check, write, kind = std::string(kind)](const py::object& path, const py::object& data) {
          write(PathOf(path), check(FromPython(data, kind), kind));
        },
        py::arg("path"), py::arg("data"),
        (std::string("Checks a dict as a ") + schema + " file is checked, then writes it atomically.").c_str());
}

}  // namespace

void RegisterFormats(py::module_& m) {
  JsonFormat(
      m, "model", "pneumo.model/1", [](const std::string& p) { return model::ToJson(model::ReadModel(p)); },
      [](const nlohmann::json& j, const std::string& n) { return model::ModelFromJson(j, n); },
      [](const std::string& p, const model::Model& x) { model::WriteModel(p, x); });
  JsonFormat(
      m, "box", "pneumo.box/1", [](const std::string& p) { return model::ToJson(model::ReadBox(p)); },
      [](const nlohmann::json& j, const std::string& n) { return model::BoxFromJson(j, n); },
      [](const std::string& p, const model::UncertaintyBox& x) { model::WriteBox(p, x); });
  JsonFormat(
      m, "gains", "pneumo.gains/1", [](const std::string& p) { return model::ToJson(model::ReadGains(p)); },
      [](const nlohmann::json& j, const std::string& n) { return model::GainsFromJson(j, n); },
      [](const std::string& p, const model::Gains& x) { model::WriteGains(p, x); });
  JsonFormat(
      m, "trajectory", "pneumo.trajectory/1",
      [](const std::string& p) { return model::ToJson(model::ReadTrajectory(p)); },
      [](const nlohmann::json& j, const std::string& n) { return model::TrajectoryFromJson(j, n); },
      [](const std::string& p, const model::Trajectory& x) { model::WriteTrajectory(p, x); });
  JsonFormat(
      m, "spec", "pneumo.spec/1", [](const std::string& p) { return validate::ToJson(validate::ReadSpec(p)); },
      [](const nlohmann::json& j, const std::string& n) { return validate::SpecFromJson(j, n); },
      [](const std::string& p, const validate::Spec& x) { model::WriteJsonFile(p, validate::ToJson(x)); });
  JsonFormat(
      m, "rig", "pneumo.rig/1", [](const std::string& p) { return rig::ToJson(rig::ReadRigParams(p)); },
      [](const nlohmann::json& j, const std::string& n) { return rig::RigParamsFromJson(j, n); },
      [](const std::string& p, const rig::RigParams& x) { model::WriteJsonFile(p, rig::ToJson(x)); });

  m.def("read_log", [](const py::object& path) { return LogToDict(model::ReadLog(PathOf(path))); },
        py::arg("path"),
        "Reads a pneumo.log/1 rig log: metadata and SI columns as NumPy arrays (t_s, u_V, p_P_Pa, "
        "p_N_Pa, y_m; v_m_s, a_m_s2, y_ref_m or None). FormatError names file, line and column.");
  m.def("write_log",
        [](const py::object& path, const py::object& log) {
          model::WriteLog(PathOf(path), LogFromDict(log, NameOf(path, "log")));
        },
        py::arg("path"), py::arg("log"),
        "Checks a log dict as read_log's files are checked, then writes it as pneumo.log/1 (SI).");
  m.def("read_flow", [](const py::object& path) { return FlowToDict(model::ReadFlow(PathOf(path))); },
        py::arg("path"), "Reads pneumo.flow/1 flow-bench data: u_V, p_Pa, qm_kg_per_s as NumPy arrays.");
  m.def("write_flow",
        [](const py::object& path, const py::object& flow) {
          model::WriteFlow(PathOf(path), FlowFromDict(flow, NameOf(path, "flow")));
        },
        py::arg("path"), py::arg("flow"), "Checks a flow dict, then writes it as pneumo.flow/1 (SI).");

  m.def("default_box", [] { return ToPython(model::ToJson(model::UncertaintyBox{})); },
        "Table I of the paper as a pneumo.box/1 dict (synthesize's and validate's default box).");
  m.def("default_spec", [] { return ToPython(validate::ToJson(validate::DefaultSpec())); },
        "The built-in pass rule (= data/spec_default.json) as a pneumo.spec/1 dict.");
  m.def("default_rig", [] { return ToPython(rig::ToJson(rig::DefaultRigParams())); },
        "The virtual rig's default parameters as a pneumo.rig/1 dict.");
  m.def("paper_trajectory",
        [](double stroke_m) { return ToPython(model::ToJson(model::PaperTrajectory(stroke_m))); },
        py::arg("stroke_m") = 0.5, "The paper's reference trajectory as a pneumo.trajectory/1 dict.");
}

}  // namespace pneumo::python
