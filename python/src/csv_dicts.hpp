// The CSV formats as dicts of NumPy arrays: a `pneumo.log/1` log and `pneumo.flow/1` bench data.
//
//   log:  {"metadata": {key: str}, "mass_kg", "supply_pressure_Pa", "exhaust_pressure_Pa",
//          "temperature_K", "sample_time_s": float | None, "rig": str | None,
//          "t_s", "u_V", "p_P_Pa", "p_N_Pa", "y_m": array, "v_m_s", "a_m_s2", "y_ref_m": array |
//          None, "extra_columns": {"name[unit]": array}}
//   flow: {"metadata": {key: str}, "supply_pressure_Pa", "exhaust_pressure_Pa", "temperature_K":
//          float | None, "u_V", "p_Pa", "qm_kg_per_s": array}
// Values are SI (the readers convert units); "metadata" holds every `# key: value` line.
#pragma once

#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/log_io.hpp"

namespace pneumo::python {

// A copy of `v` as a 1-D NumPy array (the columns of logs, traces and flow files).
pybind11::array_t<double> Array(const std::vector<double>& v);

pybind11::dict LogToDict(const model::RigLog& log);
// Checked as a file is (the log is formatted and parsed again): FormatError naming `what`.
model::RigLog LogFromDict(const pybind11::handle& o, const std::string& what);

pybind11::dict FlowToDict(const model::FlowMeasurements& flow);
model::FlowMeasurements FlowFromDict(const pybind11::handle& o, const std::string& what);

}  // namespace pneumo::python
