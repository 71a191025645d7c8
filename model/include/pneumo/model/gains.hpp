// A `pneumo.gains/1` file in memory: controller settings, the embedded nominal model and the
// certificate and validation blocks (kept as JSON: they are written by later stages).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "pneumo/model/params.hpp"

namespace pneumo::model {

struct ControllerSettings {
  std::string law{"twisting"};
  double alpha_m{};        // m/s^3
  double alpha_M{};        // m/s^3
  double lambda_per_s{};   // 1/s
  double sample_time_s{0.004};
  double u_max_V{10.0};
};

struct Gains {
  ControllerSettings controller;
  Model model;
  nlohmann::json certificate;  // null when absent
  nlohmann::json validation;   // null when absent
  // How the gains were chosen (pneumo tune: objective, scenarios, operating envelope); null
  // when absent. An extra key of pneumo's; readers that do not know it ignore it.
  nlohmann::json tuning;
};

}  // namespace pneumo::model
