#include "csv_dicts.hpp"

#include <optional>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

namespace py = pybind11;

namespace pneumo::python {

py::array_t<double> Array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

namespace {

py::object ArrayOrNone(const std::vector<double>& v) {
  if (v.empty()) return py::none();
  return Array(v);
}

py::object Optional(const std::optional<double>& x) {
  return x ? py::object(py::float_(*x)) : py::object(py::none());
}

py::dict Metadata(const std::vector<std::pair<std::string, std::string>>& metadata) {
  py::dict out;
  for (const auto& [key, value] : metadata) out[py::str(key)] = value;
  return out;
}

std::vector<std::pair<std::string, std::string>> MetadataFrom(const py::dict& d) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!d.contains("metadata") || d["metadata"].is_none()) return out;
  for (const auto& [key, value] : d["metadata"].cast<py::dict>())
    out.emplace_back(py::str(key).cast<std::string>(), py::str(value).cast<std::string>());
  return out;
}

std::vector<double> Column(const py::dict& d, const char* key, bool required, const std::string& what) {
  if (!d.contains(key) || d[key].is_none()) {
    if (required) throw py::key_error(what + ": missing '" + key + "'");
    return {};
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(d[key]);
  if (!a || a.ndim() != 1)
    throw py::type_error(what + ": '" + key + "' must be a one-dimensional sequence of numbers");
  return {a.data(), a.data() + a.size()};
}

std::optional<double> Number(const py::dict& d, const char* key) {
  if (!d.contains(key) || d[key].is_none()) return std::nullopt;
  return d[key].cast<double>();
}

}  // namespace

py::dict LogToDict(const model::RigLog& log) {
  py::dict d;
  d["metadata"] = Metadata(log.metadata);
  d["rig"] = log.rig ? py::object(py::str(*log.rig)) : py::object(py::none());
  d["mass_kg"] = Optional(log.mass_kg);
  d["supply_pressure_Pa"] = Optional(log.supply_pressure_Pa);
  d["exhaust_pressure_Pa"] = Optional(log.exhaust_pressure_Pa);
  d["temperature_K"] = Optional(log.temperature_K);
  d["sample_time_s"] = Optional(log.sample_time_s);
  d["t_s"] = Array(log.t_s);
  d["u_V"] = Array(log.u_V);
  d["p_P_Pa"] = Array(log.p_P_Pa);
  d["p_N_Pa"] = Array(log.p_N_Pa);
  d["y_m"] = Array(log.y_m);
  d["v_m_s"] = ArrayOrNone(log.v_m_s);
  d["a_m_s2"] = ArrayOrNone(log.a_m_s2);
  d["y_ref_m"] = ArrayOrNone(log.y_ref_m);
  py::dict extra;
  for (const auto& [header, values] : log.extra_columns) extra[py::str(header)] = Array(values);
  d["extra_columns"] = extra;
  return d;
}

model::RigLog LogFromDict(const py::handle& o, const std::string& what) {
  if (!py::isinstance<py::dict>(o)) throw py::type_error(what + ": expected a path or a log dict");
  const py::dict d = py::reinterpret_borrow<py::dict>(o);
  model::RigLog log;
  log.metadata = MetadataFrom(d);
  if (d.contains("rig") && !d["rig"].is_none()) log.rig = d["rig"].cast<std::string>();
  log.mass_kg = Number(d, "mass_kg");
  log.supply_pressure_Pa = Number(d, "supply_pressure_Pa");
  log.exhaust_pressure_Pa = Number(d, "exhaust_pressure_Pa");
  log.temperature_K = Number(d, "temperature_K");
  log.sample_time_s = Number(d, "sample_time_s");
  log.t_s = Column(d, "t_s", true, what);
  log.u_V = Column(d, "u_V", true, what);
  log.p_P_Pa = Column(d, "p_P_Pa", true, what);
  log.p_N_Pa = Column(d, "p_N_Pa", true, what);
  log.y_m = Column(d, "y_m", true, what);
  log.v_m_s = Column(d, "v_m_s", false, what);
  log.a_m_s2 = Column(d, "a_m_s2", false, what);
  log.y_ref_m = Column(d, "y_ref_m", false, what);
  if (d.contains("extra_columns") && !d["extra_columns"].is_none())
    for (const auto& [header, values] : d["extra_columns"].cast<py::dict>()) {
      py::dict one;
      one["c"] = values;
      log.extra_columns.emplace_back(py::str(header).cast<std::string>(), Column(one, "c", true, what));
    }
  for (const auto* column : {&log.u_V, &log.p_P_Pa, &log.p_N_Pa, &log.y_m})
    if (column->size() != log.t_s.size())
      throw py::value_error(what + ": every column must have as many values as 't_s'");
  for (const auto* column : {&log.v_m_s, &log.a_m_s2, &log.y_ref_m})
    if (!column->empty() && column->size() != log.t_s.size())
      throw py::value_error(what + ": every column must have as many values as 't_s'");
  for (const auto& [header, values] : log.extra_columns)
    if (values.size() != log.t_s.size())
      throw py::value_error(what + ": extra column '" + header + "' must have as many values as 't_s'");
  // The file's checks (time increasing, pressures > 0, ranges), with the file's messages.
  return model::ParseLog(model::FormatLog(log), what);
}

py::dict FlowToDict(const model::FlowMeasurements& flow) {
  py::dict d;
  d["metadata"] = Metadata(flow.metadata);
  d["supply_pressure_Pa"] = Optional(flow.supply_pressure_Pa);
  d["exhaust_pressure_Pa"] = Optional(flow.exhaust_pressure_Pa);
  d["temperature_K"] = Optional(flow.temperature_K);
  d["u_V"] = Array(flow.u_V);
  d["p_Pa"] = Array(flow.p_Pa);
  d["qm_kg_per_s"] = Array(flow.qm_kg_per_s);
  return d;
}

model::FlowMeasurements FlowFromDict(const py::handle& o, const std::string& what) {
  if (!py::isinstance<py::dict>(o)) throw py::type_error(what + ": expected a path or a flow dict");
  const py::dict d = py::reinterpret_borrow<py::dict>(o);
  model::FlowMeasurements flow;
  flow.metadata = MetadataFrom(d);
  flow.supply_pressure_Pa = Number(d, "supply_pressure_Pa");
  flow.exhaust_pressure_Pa = Number(d, "exhaust_pressure_Pa");
  flow.temperature_K = Number(d, "temperature_K");
  flow.u_V = Column(d, "u_V", true, what);
  flow.p_Pa = Column(d, "p_Pa", true, what);
  flow.qm_kg_per_s = Column(d, "qm_kg_per_s", true, what);
  if (flow.p_Pa.size() != flow.u_V.size() || flow.qm_kg_per_s.size() != flow.u_V.size())
    throw py::value_error(what + ": 'u_V', 'p_Pa' and 'qm_kg_per_s' must have as many values");
  return model::ParseFlow(model::FormatFlow(flow), what);
}

}  // namespace pneumo::python
