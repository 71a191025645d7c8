// Printing closed-loop metrics for people (a table in mm, V) and machines (JSON in SI).
#pragma once

#include <nlohmann/json.hpp>

#include "pneumo/validate/metrics.hpp"

namespace pneumo::apps {

nlohmann::json MetricsToJson(const validate::Metrics& m);
void PrintMetrics(const validate::Metrics& m);

}  // namespace pneumo::apps
