// Each area of the module registers its functions on it.
#pragma once

#include <pybind11/pybind11.h>

namespace pneumo::python {

void RegisterFormats(pybind11::module_& m);
void RegisterSimulate(pybind11::module_& m);
void RegisterIdentify(pybind11::module_& m);
void RegisterSynthesize(pybind11::module_& m);
void RegisterTune(pybind11::module_& m);
void RegisterValidate(pybind11::module_& m);

}  // namespace pneumo::python
