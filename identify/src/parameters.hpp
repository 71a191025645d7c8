// The fitted parameters in the fit's normalized units (private). Conversions to the model are in
// parameters.cpp.
#pragma once

#include <string>
#include <vector>

#include "pneumo/model/params.hpp"
#include "scaling.hpp"

namespace pneumo::identify::detail {

struct Parameters {
  double k{1.2};
  std::vector<double> flow[2];     // chamber P, N: 3 (degree + 1) z-basis coefficients
  double dead_volume[2]{};         // V0 / (S stroke) for P, N
  double mechanics[2]{};           // b / (force_scale / velocity_scale), F_dry / force_scale
  std::vector<double> mass;        // M_log / prior_log
  double valve_lag_ms{};           // the valves' spool lag [ms], when fitted
};

// Initial values from a model (flows projected onto the z basis).
Parameters ParametersOf(const model::Model& m, const Scaling& s, std::size_t logs);

// The model: `initial` with the fitted values; `mass_kg` = midpoint of the fitted masses' range.
model::Model ModelOf(const model::Model& initial, const Scaling& s, const Parameters& p,
                     const std::vector<double>& mass_prior_kg);

double ViscousOf(const Scaling& s, const Parameters& p);
double DryFrictionOf(const Scaling& s, const Parameters& p);

// Names of the shared parameters in block order: k, flow P, flow N, [V0 P, V0 N], [valve lag],
// b, F_dry, then one mass per log.
std::vector<std::string> ParameterNames(int degree, bool dead_volumes, bool valve_lag,
                                        const std::vector<std::string>& log_names);

}  // namespace pneumo::identify::detail
