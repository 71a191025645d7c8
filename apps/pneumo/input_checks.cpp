#include "input_checks.hpp"

#include <exception>
#include <stdexcept>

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

}  // namespace pneumo::apps
