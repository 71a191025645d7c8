#include "json_convert.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace py = pybind11;

namespace pneumo::python {

py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& e : j) out.append(ToPython(e));
      return py::object(std::move(out));
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [key, value] : j.items()) out[py::str(key)] = ToPython(value);
      return py::object(std::move(out));
    }
    default: throw std::invalid_argument("a JSON value of a kind Python has no type for");
  }
}

nlohmann::json FromPython(const py::handle& o, const std::string& what) {
  if (o.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) {
    // Negative ones as signed, the rest (seeds up to 2^64 - 1) as unsigned.
    const py::int_ i = py::reinterpret_borrow<py::int_>(o);
    if (py::bool_(i < py::int_(0))) return i.cast<std::int64_t>();
    return i.cast<std::uint64_t>();
  }
  if (py::isinstance<py::float_>(o)) return o.cast<double>();
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::isinstance<py::dict>(o)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(o)) {
      if (!py::isinstance<py::str>(key))
        throw py::type_error(what + ": a key is not a str: " + py::repr(key).cast<std::string>());
      const std::string k = key.cast<std::string>();
      out[k] = FromPython(value, what + "/" + k);
    }
    return out;
  }
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    nlohmann::json out = nlohmann::json::array();
    std::size_t index = 0;
    for (const auto& e : o) out.push_back(FromPython(e, what + "/" + std::to_string(index++)));
    return out;
  }
  // NumPy scalars and arrays: through their Python equivalents.
  if (py::hasattr(o, "tolist")) return FromPython(o.attr("tolist")(), what);
  throw py::type_error(what + ": cannot be written as JSON: " +
                       py::repr(py::type::handle_of(o)).cast<std::string>());
}

}  // namespace pneumo::python
