// The `pneumo` Python module: the formats as dicts, one closed loop as NumPy arrays, and the
// stages with the CLI's options and JSON.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/model/errors.hpp"

namespace py = pybind11;

PYBIND11_MODULE(pneumo, m) {
  m.doc() =
      "pneumo: from rig logs to certified, validated sliding-mode gains (formats, simulate, "
      "identify, synthesize, check_gains, tune, validate). Files are given as paths or as the "
      "dicts read_* return; results are the dicts of the CLI's --json.";
  m.attr("__version__") = PNEUMO_VERSION;
  // A user's malformed file or dict: the message names the file (or argument) and the place.
  py::register_exception<pneumo::model::FormatError>(m, "FormatError", PyExc_ValueError);
  pneumo::identify::InitSolverLogging("pneumo");
  pneumo::python::RegisterFormats(m);
  pneumo::python::RegisterSimulate(m);
  pneumo::python::RegisterIdentify(m);
  pneumo::python::RegisterSynthesize(m);
  pneumo::python::RegisterTune(m);
  pneumo::python::RegisterValidate(m);
}
