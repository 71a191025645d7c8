// What the module's functions take: a file (str or os.PathLike) or the file's content as a dict
// (as the read_* functions return it), checked by the same readers as a file.
#pragma once

#include <filesystem>
#include <mutex>
#include <sstream>
#include <string>

#include <pybind11/pybind11.h>

#include "pneumo/model/box.hpp"
#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/params.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/rig/rig_params.hpp"
#include "pneumo/validate/spec.hpp"

namespace pneumo::python {

// True for str and os.PathLike.
bool IsPath(const pybind11::handle& o);
std::string PathOf(const pybind11::handle& o);
// The name used in messages: the path, else `what` (the argument's name).
std::string NameOf(const pybind11::handle& o, const std::string& what);

model::Model ModelArg(const pybind11::handle& o, const std::string& what);
model::UncertaintyBox BoxArg(const pybind11::handle& o, const std::string& what);
model::Gains GainsArg(const pybind11::handle& o, const std::string& what);
model::Trajectory TrajectoryArg(const pybind11::handle& o, const std::string& what);
validate::Spec SpecArg(const pybind11::handle& o, const std::string& what);
rig::RigParams RigArg(const pybind11::handle& o, const std::string& what);
model::RigLog LogArg(const pybind11::handle& o, const std::string& what);
model::FlowMeasurements FlowArg(const pybind11::handle& o, const std::string& what);

// A fresh directory under TMPDIR, removed with everything in it when this goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// The kinds of file FileArg writes.
enum class FileKind { kModel, kBox, kGains, kTrajectory, kSpec, kRig, kLog, kFlow };

// A path for a file argument, for the CLI's code that reads files: the path itself, or the dict,
// checked by the reader of `kind`, written as `name` into `dir` (that path is then the name the
// CLI's messages and JSON give it).
std::string FileArg(const pybind11::handle& o, const std::string& what, FileKind kind,
                        const TempDir& dir, const std::string& name);

// What the CLI's code prints on std::cout while this lives (one capture at a time).
class CaptureStdout {
 public:
  CaptureStdout();
  ~CaptureStdout();
  CaptureStdout(const CaptureStdout&) = delete;
  CaptureStdout& operator=(const CaptureStdout&) = delete;
  std::string text() const { return out_.str(); }

 private:
  std::lock_guard<std::mutex> lock_;
  std::ostringstream out_;
  std::streambuf* saved_;
};

// ValueError "NAME must be in [LO, HI], found X", as the CLI's range checks.
void CheckRange(const char* name, double value, double lower, double upper);

// A count: an integer (Python's or one with __index__, as numpy's) in [LO, HI]. A bool is an int
// to Python and is refused (TypeError), or True would be a count of 1.
std::size_t CountArg(const pybind11::handle& value, const char* name, double lower, double upper);

}  // namespace pneumo::python
