// The operating envelope that tuning and validation cover: the identified box widened to the
// payloads the machine will carry. The logs' masses are what was on the carriage that day; the
// box is relative to one nominal mass, so the nominal moves to the middle of the widened range.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "pneumo/model/box.hpp"
#include "pneumo/model/params.hpp"

namespace pneumo::tune {

struct MassRange {
  double lo_kg{};
  double hi_kg{};
};

// "15:50" -> {15, 50}; throws std::invalid_argument naming the text unless 0 < lo <= hi, finite.
MassRange ParseMassRange(const std::string& text);

// The model's true-mass range under the box: [M (1 - r), M (1 + r)].
MassRange BoxMassRange(const model::Model& nominal, const model::UncertaintyBox& box);

// Widens `box` and re-centres `nominal`'s mass so that the box's mass range is the union of its
// own and `range`. Only the mass changes: every other bound stays relative to the same nominal.
void WidenMass(const MassRange& range, model::Model* nominal, model::UncertaintyBox* box);

nlohmann::json ToJson(const MassRange& range);

}  // namespace pneumo::tune
