// The result as JSON: the model's `fit` block and what the CLI prints with --json.
#include <cmath>

#include "coverage.hpp"
#include "pneumo/identify/report.hpp"
#include "pneumo/model/json_io.hpp"

namespace pneumo::identify {
namespace {

// NaN and infinity are not JSON: null.
nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json ToJson(const LogFit& f) {
  return {{"name", f.name},
          {"samples", f.samples},
          {"mass_kg", Number(f.mass_kg)},
          {"mass_std_kg", Number(f.mass_std_kg)},
          {"mass_prior_kg", Number(f.mass_prior_kg)},
          {"p_P_fit_percent", Number(f.p_P_fit_percent)},
          {"p_N_fit_percent", Number(f.p_N_fit_percent)},
          {"position_fit_percent", Number(f.position_fit_percent)}};
}

}  // namespace

nlohmann::json ResultToJson(const IdentifyResult& r) {
  nlohmann::json fit;
  fit["status"] = ToString(r.status);
  fit["message"] = r.message;
  fit["method"] =
      "equation error (Savitzky-Golay derivatives, linear least squares, 1-D search of k), then "
      "output error in Ceres: multiple shooting, RK4 of eq. 1-4 in the residuals (Jacobian by its "
      "forward sensitivities), "
      "continuity residuals, per-sample Huber loss, bounds and flow-shape penalties";
  fit["flow_degree"] = r.flow_degree;
  if (r.flow_degree_lowered_from != 0)
    fit["flow_degree_lowered"] = {{"from", r.flow_degree_lowered_from}, {"why", r.flow_degree_note}};
  if (r.friction_rate.samples > 0)
    fit["friction_rate"] = {{"rate_N_per_s", r.friction_rate.rate_N_per_s},
                            {"coulomb_N", r.friction_rate.coulomb_N},
                            {"stribeck_drop_N", r.friction_rate.stribeck_drop_N},
                            {"stribeck_velocity_m_s", r.friction_rate.stribeck_velocity_m_s},
                            {"acceleration_m_s2", r.friction_rate.acceleration_m_s2},
                            {"sliding_samples", r.friction_rate.samples}};
  if (!r.valve_prior_note.empty()) fit["valve_prior"] = r.valve_prior_note;
  {
    nlohmann::json lag = {{"lag_s", r.valve_lag_s}, {"estimated", r.valve_lag_estimated},
                          {"meaning", "first-order spool lag the logs' u was put through before "
                                      "the static flow functions (dx/dt = (u - x) / lag)"}};
    if (r.valve_lag_estimated) {
      lag["at_range_end"] = r.valve_lag_at_range_end;
      lag["method"] = r.valve_lag_scores.empty() ? "fitted with the model" : "scan of fits";
      if (r.valve_lag_scores.empty()) lag["sd_s"] = r.valve_lag_sd_s;
      if (std::isfinite(r.valve_lag_first_pass_s)) lag["first_pass_s"] = r.valve_lag_first_pass_s;
      if (!r.valve_lag_first_pass_note.empty()) lag["first_pass_note"] = r.valve_lag_first_pass_note;
    }
    if (!r.valve_lag_scores.empty()) {
      nlohmann::json scores = nlohmann::json::array();
      for (const auto& [lag_s, fit_percent] : r.valve_lag_scores)
        scores.push_back({{"lag_s", lag_s}, {"pressure_fit_percent", fit_percent}});
      lag["scores"] = scores;
    }
    fit["valve_lag"] = lag;
  }
  if (!r.mass_prior_note.empty()) fit["mass_prior_note"] = r.mass_prior_note;
  if (!r.dead_volumes_note.empty())
    fit["dead_volumes"] = {{"estimated", r.dead_volumes_estimated}, {"note", r.dead_volumes_note}};
  fit["degree_criterion"] =
      "smallest degree whose blocked cross-validated RMS of the simulated pressures [Pa] (each "
      "fold's equation-error flows driving the pressure equations with the log's u, y, v over "
      "the whole log, scored on the held-out fold) is within the tolerance of the best degree's";
  nlohmann::json cv = nlohmann::json::object();
  for (std::size_t d = 0; d < r.degree_cv_rms.size(); ++d)
    if (std::isfinite(r.degree_cv_rms[d])) cv[std::to_string(d + 1)] = r.degree_cv_rms[d];
  fit["degree_cv_rms"] = cv;
  fit["fit_percent_definition"] =
      "100 (1 - |x_model - x| / |x - mean x|); pressures from the pressure equations driven by "
      "the log's u, y, v; position predicted 0.2 s ahead from the measured state";
  nlohmann::json logs = nlohmann::json::array();
  for (const auto& f : r.logs) logs.push_back(ToJson(f));
  fit["logs"] = logs;
  nlohmann::json validation = nlohmann::json::array();
  for (const auto& f : r.validation) validation.push_back(ToJson(f));
  fit["validation"] = validation;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& p : r.parameters)
    params[p.name] = {{"value", Number(p.value)}, {"std", Number(p.std_dev)}};
  fit["parameters"] = params;
  fit["parameters_note"] =
      "flow coefficients *_z<j> are in the basis z^j, z = (p - p_mid) / p_half over "
      "[exhaust, supply], in kg/s (phi) or kg/s/V (psi); std from the inverse of the shared "
      "parameters' information (segment states marginalized) scaled by the residual variance "
      "factor";
  nlohmann::json corr = nlohmann::json::array();
  for (const auto& c : r.correlations) corr.push_back({{"a", c.a}, {"b", c.b}, {"rho", c.rho}});
  fit["strong_correlations"] = corr;
  nlohmann::json weak = nlohmann::json::array();
  for (const auto& w : r.weak_directions) {
    nlohmann::json comp = nlohmann::json::object();
    for (const auto& [name, value] : w.components) comp[name] = value;
    weak.push_back({{"relative_eigenvalue", w.relative_eigenvalue}, {"components", comp}});
  }
  fit["poorly_identifiable_directions"] = weak;
  fit["condition_number"] = Number(r.condition_number);
  fit["solver"] = {{"iterations", r.iterations},
                   {"initial_cost", Number(r.initial_cost)},
                   {"final_cost", Number(r.final_cost)},
                   {"time_s", Number(r.solve_time_s)}};
  nlohmann::json out;
  if (r.coverage.assessed || !r.coverage.operating.empty())
    fit["coverage"] = detail::CoverageToJson(r.coverage);
  out["status"] = ToString(r.status);
  out["message"] = r.message;
  out["fit"] = fit;
  out["box"] = model::ToJson(r.box);
  return out;
}

}  // namespace pneumo::identify
