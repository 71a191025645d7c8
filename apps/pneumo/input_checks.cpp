#include "input_checks.hpp"

#include <exception>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "pneumo/model/atomic_file.hpp"

namespace pneumo::apps {

void CheckTrajectoryFits(const model::Trajectory& trajectory, const std::string& name,
                         const model::Model& model, const std::string& model_name,
                         const rig::RigParams* rig) {
  model::CheckWithinStroke(trajectory, name, model.geometry.stroke_m,
                           "the stroke of " + model_name);
  if (rig != nullptr) {
    model::CheckWithinStroke(trajectory, name, -rig->upper_stop_m(), rig->upper_stop_m(),
                             "the rig's end stops");
  }
}

void CheckOutput(const std::string& flag, const std::string& path) {
  try {
    model::CheckWritable(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(flag + ": " + e.what());
  }
}

void CheckOutputDirectory(const std::string& flag, const std::string& dir) {
  try {
    model::CheckDirectoryWritable(dir);
  } catch (const std::exception& e) {
    throw std::runtime_error(flag + ": " + e.what());
  }
}

namespace {

namespace fs = std::filesystem;

// The path made absolute and normal: symbolic links resolved in the part that exists, "." and
// ".." and a trailing "/" gone.
fs::path Normalised(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec_a, ec_b;
  if (fs::exists(a, ec_a) && fs::exists(b, ec_b)) {
    std::error_code ec;
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  return Normalised(a) == Normalised(b);
}

// `path` lies somewhere below the directory `dir` (not `dir` itself).
bool Inside(const std::string& path, const std::string& dir) {
  const fs::path p = Normalised(path), d = Normalised(dir);
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi)
    if (pi == p.end() || *pi != *di) return false;
  return pi != p.end();
}

[[noreturn]] void Refuse(const CommandPath& output, const std::string& why) {
  throw std::runtime_error(output.name + ": " + output.path + " " + why);
}

}  // namespace

void CheckOutputsApart(const std::vector<CommandPath>& inputs, const std::vector<CommandPath>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const CommandPath& out = outputs[i];
    if (out.path.empty()) continue;
    for (const CommandPath& in : inputs) {
      if (in.path.empty()) continue;
      if (SameFile(out.path, in.path))
        Refuse(out, "is also " + in.name + " (an input): refusing to overwrite it");
      if (out.directory && Inside(in.path, out.path))
        Refuse(out, "contains " + in.path + ", " + in.name + " (an input): refusing to write into it");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const CommandPath& other = outputs[j];
      if (other.path.empty()) continue;
      if (SameFile(out.path, other.path))
        Refuse(out, "is also where " + other.name + " writes (another output): refusing to write both to it");
      if (other.directory && Inside(out.path, other.path))
        Refuse(out, "lies in " + other.path + ", the directory " + other.name +
                        " writes (another output): refusing to write both to it");
      if (out.directory && Inside(other.path, out.path))
        Refuse(out, "contains " + other.path + ", where " + other.name +
                        " writes (another output): refusing to write both to it");
    }
  }
}

}  // namespace pneumo::apps
