// The validation block of a `pneumo.gains/1` file: what a Monte Carlo of the sampled plant showed
// (pneumo validate and pneumo tune write it; validate/validation_json.hpp lists every field).
// Gains keeps the block verbatim (aggregates, worst runs, the spec are for people and reports);
// code reads it only through ValidationFromJson, which refuses a block without the fields that
// say what was run and what came out.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/box.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::model {

struct ValidationBlock {
  bool passed{};                       // the spec held (the runtime's gate requires it)
  std::string plant;                   // "model" or "rig"
  std::size_t runs{};                  // all runs: nominal, corners and random
  std::uint64_t seed{};
  std::string sampling_method;         // "lhs" or "uniform"
  std::size_t random_runs{};
  UncertaintyBox box;                  // the box as sampled
  std::string box_source;              // where that box came from, in words
  std::size_t failures{};              // runs that broke a rule
  double failure_probability_upper{};  // Clopper-Pearson bound at the spec's confidence
  std::optional<Trajectory> trajectory;  // the reference the runs followed
  std::optional<Binding> binds;        // absent in files written before binding (the gate refuses)
};

// `block` is the value of /validation in `file`. FormatError "FILE: /validation/FIELD: what" for
// a missing field, a wrong type, a non-finite number, or `passed` and `verdict/pass` disagreeing.
ValidationBlock ValidationFromJson(const nlohmann::json& block, const std::string& file);
// The validation of `gains` (read from `file`), std::nullopt when it has none.
std::optional<ValidationBlock> ValidationOf(const Gains& gains, const std::string& file);

}  // namespace pneumo::model
