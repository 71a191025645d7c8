// Which reference pneumo-run drives: the validation says the spec held on one trajectory (the
// gains file's /validation/trajectory), and another one is not covered by it.
#pragma once

#include <optional>
#include <string>

#include "pneumo/model/gains.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::runtime {

struct TrajectoryChoice {
  model::Trajectory trajectory;
  // "validated" (the gains file's), "given" (the same as the validated one, or none to compare
  // with), "other" (differs, let through by allow_other), or "paper" (neither).
  std::string source;
};

// The validated trajectory when none is given; the given one when it has the same segments
// (model::SameSegments) or the gains have none; the paper's when neither. A given trajectory that
// differs from the validated one throws model::FormatError "GIVEN: the gains GAINS were
// validated on another trajectory (/validation/trajectory) ..." unless allow_other.
TrajectoryChoice ChooseTrajectory(const model::Gains& gains, const std::string& gains_name,
                                  const std::optional<model::Trajectory>& given,
                                  const std::string& given_name, bool allow_other);

}  // namespace pneumo::runtime
