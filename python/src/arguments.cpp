#include "arguments.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>


#include "csv_dicts.hpp"
#include "json_convert.hpp"
#include "pneumo/model/json_io.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {

std::mutex& CaptureMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

bool IsPath(const py::handle& o) {
  return py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__");
}

std::string PathOf(const py::handle& o) {
  return py::str(py::module_::import("os").attr("fspath")(o)).cast<std::string>();
}

std::string NameOf(const py::handle& o, const std::string& what) { return IsPath(o) ? PathOf(o) : what; }

model::Model ModelArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? model::ReadModel(PathOf(o)) : model::ModelFromJson(FromPython(o, what), what);
}
model::UncertaintyBox BoxArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? model::ReadBox(PathOf(o)) : model::BoxFromJson(FromPython(o, what), what);
}
model::Gains GainsArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? model::ReadGains(PathOf(o)) : model::GainsFromJson(FromPython(o, what), what);
}
model::Trajectory TrajectoryArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? model::ReadTrajectory(PathOf(o))
                   : model::TrajectoryFromJson(FromPython(o, what), what);
}
validate::Spec SpecArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? validate::ReadSpec(PathOf(o)) : validate::SpecFromJson(FromPython(o, what), what);
}
rig::RigParams RigArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? rig::ReadRigParams(PathOf(o)) : rig::RigParamsFromJson(FromPython(o, what), what);
}
model::RigLog LogArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? model::ReadLog(PathOf(o)) : LogFromDict(o, what);
}
model::FlowMeasurements FlowArg(const py::handle& o, const std::string& what) {
  return IsPath(o) ? model::ReadFlow(PathOf(o)) : FlowFromDict(o, what);
}

TempDir::TempDir() {
  static std::atomic<unsigned> counter{0};
  std::random_device entropy;
  const auto base = std::filesystem::temp_directory_path();
  for (int attempt = 0;; ++attempt) {
    path_ = base / ("pneumo-python-" + std::to_string(entropy()) + "-" + std::to_string(counter++));
    if (std::filesystem::create_directory(path_)) return;
    if (attempt > 100) throw std::runtime_error("cannot create a temporary directory in " + base.string());
  }
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string FileArg(const py::handle& o, const std::string& what, FileKind kind,
                        const TempDir& dir, const std::string& name) {
  if (IsPath(o)) return PathOf(o);
  const std::string path = dir.File(name);
  switch (kind) {
    case FileKind::kModel: model::WriteModel(path, ModelArg(o, what)); break;
    case FileKind::kBox: model::WriteBox(path, BoxArg(o, what)); break;
    case FileKind::kGains: model::WriteGains(path, GainsArg(o, what)); break;
    case FileKind::kTrajectory: model::WriteTrajectory(path, TrajectoryArg(o, what)); break;
    case FileKind::kSpec: model::WriteJsonFile(path, validate::ToJson(SpecArg(o, what))); break;
    case FileKind::kRig: model::WriteJsonFile(path, rig::ToJson(RigArg(o, what))); break;
    case FileKind::kLog: model::WriteLog(path, LogArg(o, what)); break;
    case FileKind::kFlow: model::WriteFlow(path, FlowArg(o, what)); break;
  }
  return path;
}

CaptureStdout::CaptureStdout() : lock_(CaptureMutex()), saved_(std::cout.rdbuf(out_.rdbuf())) {}

CaptureStdout::~CaptureStdout() { std::cout.rdbuf(saved_); }

std::size_t CountArg(const py::handle& value, const char* name, double lower, double upper) {
  if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
    throw py::type_error(std::string(name) + ": an integer, found " + py::repr(value).cast<std::string>());
  const py::int_ index = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  const double v = PyLong_AsDouble(index.ptr());  // beyond a double: +-inf is out of any range
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    CheckRange(name, INFINITY, lower, upper);
  }
  CheckRange(name, v, lower, upper);
  return static_cast<std::size_t>(v);
}

void CheckRange(const char* name, double value, double lower, double upper) {
  if (!(value >= lower && value <= upper)) {
    char text[200];
    std::snprintf(text, sizeof text, "%s must be in [%g, %g], found %g", name, lower, upper, value);
    throw py::value_error(text);
  }
}

}  // namespace pneumo::python
