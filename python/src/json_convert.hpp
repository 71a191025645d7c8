// JSON values as Python objects and back: dict, list, str, bool, int, float, None.
#pragma once

#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace pneumo::python {

pybind11::object ToPython(const nlohmann::json& j);
// `what` names the argument in messages ("model: /geometry: cannot be a set").
nlohmann::json FromPython(const pybind11::handle& object, const std::string& what);

}  // namespace pneumo::python
