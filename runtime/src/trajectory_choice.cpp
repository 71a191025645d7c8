#include "pneumo/runtime/trajectory_choice.hpp"

#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/validation_block.hpp"

namespace pneumo::runtime {
namespace {

// The trajectory of the validation block, when it has one.
std::optional<model::Trajectory> Validated(const model::Gains& gains, const std::string& name) {
  if (gains.validation.is_null()) return std::nullopt;
  return model::ValidationFromJson(gains.validation, name).trajectory;
}

}  // namespace

TrajectoryChoice ChooseTrajectory(const model::Gains& gains, const std::string& gains_name,
                                  const std::optional<model::Trajectory>& given,
                                  const std::string& given_name, bool allow_other) {
  const std::optional<model::Trajectory> validated = Validated(gains, gains_name);
  if (!given) {
    if (validated) return {*validated, "validated"};
    return {model::PaperTrajectory(gains.model.geometry.stroke_m), "paper"};
  }
  if (!validated || model::SameSegments(*given, *validated, 1e-6)) return {*given, "given"};
  if (!allow_other) {
    throw model::FormatError(given_name + ": the gains " + gains_name +
                             " were validated on another trajectory (/validation/trajectory); "
                             "leave --trajectory out to run that one, or "
                             "--allow-other-trajectory to run this one anyway");
  }
  return {*given, "other"};
}

}  // namespace pneumo::runtime
