#include "pneumo/model/model_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pneumo/model/errors.hpp"

namespace pneumo::model {

State RestState(const Model& model, double y_m) {
  const double S_P = model.geometry.area_P_m2, S_N = model.geometry.area_N_m2;
  const double mean = 0.5 * (model.supply_pressure_Pa + model.exhaust_pressure_Pa);
  // S_P p_P - S_N p_N = F_ext with p_P + p_N = 2 mean.
  const double p_P = (model.mechanics.external_force_N + 2.0 * S_N * mean) / (S_P + S_N);
  return {p_P, 2.0 * mean - p_P, 0.0, y_m};
}

State ModelPlant::System::Rate(const State& x, Motion motion) const {
  if (motion == Motion::kStuck) {
    State d = Derivative(*params, u_V, State{x.p_P_Pa, x.p_N_Pa, 0.0, x.y_m}, 0.0);
    d.v_m_s = 0.0;
    d.y_m = 0.0;
    return d;
  }
  double friction = dry_friction_N;
  if (stribeck_velocity_m_s > 0.0) {
    const double r = x.v_m_s / stribeck_velocity_m_s;
    friction += (breakaway_N - dry_friction_N) * std::exp(-r * r);
  }
  return Derivative(*params, u_V, x, Direction(motion) * friction);
}

double BreakawayRatio(const Model& model) {
  const nlohmann::json& fit = model.fit;
  if (!fit.is_object() || !fit.contains("breakaway_friction_N") || !fit.at("breakaway_friction_N").is_number())
    return 1.0;
  const double ratio = fit.at("breakaway_friction_N").get<double>() / model.mechanics.dry_friction_N;
  return std::isfinite(ratio) ? std::max(1.0, ratio) : 1.0;
}

namespace {

// A number identify wrote into the model's fit block, fit.<block>.<key>; 0 when the model does
// not say. Throws naming it when it is not `valid` (a NaN for anything but a number).
double FitNumber(const Model& model, const char* block, const char* key, bool (*valid)(double),
                 const char* what) {
  const nlohmann::json& fit = model.fit;
  if (!fit.is_object() || !fit.contains(block) || !fit.at(block).is_object() ||
      !fit.at(block).contains(key))
    return 0.0;
  const nlohmann::json& field = fit.at(block).at(key);
  const double x = field.is_number() ? field.get<double>() : std::nan("");
  if (!valid(x))
    throw std::invalid_argument(std::string("model fit.") + block + "." + key + ": " +
                                field.dump() + " is not " + what);
  return x;
}

}  // namespace

double ValveLag(const Model& model) {
  return FitNumber(model, "valve_lag", "lag_s", [](double x) { return x >= 0.0 && x <= 0.1; },
                   "a spool lag in [0, 0.1] s");
}

double StribeckVelocity(const Model& model) {
  return FitNumber(model, "friction_rate", "stribeck_velocity_m_s",
                   [](double x) { return x > 0.0 && x < 1.0; }, "a Stribeck velocity in (0, 1) m/s");
}

ModelPlantOptions PlantOptionsOf(const Model& model, double sample_time_s) {
  ModelPlantOptions o;
  o.sample_time_s = sample_time_s;
  o.sensors.position_span_m = model.geometry.stroke_m;
  o.breakaway_ratio = BreakawayRatio(model);
  o.valve_lag_s = ValveLag(model);  // the lag its flows were identified through
  return o;
}

ModelPlant::ModelPlant(const Model& truth, const ModelPlantOptions& options)
    : truth_(truth),
      params_(ParamsOf(truth_)),
      options_(options),
      sensors_(options.sensors, options.sample_time_s, options.seed) {
  PNEUMO_THROW_UNLESS(options.max_step_s > 0.0 && options.sample_time_s > 0.0,
                      "ModelPlant: steps must be positive");
  PNEUMO_THROW_UNLESS(options.breakaway_ratio >= 1.0, "ModelPlant: breakaway_ratio must be >= 1");
  PNEUMO_THROW_UNLESS(options.valve_lag_s >= 0.0 && options.valve_lag_s <= 0.1,
                      "ModelPlant: valve_lag_s in [0, 0.1] s");
  PNEUMO_THROW_UNLESS(options.stribeck_velocity_m_s >= 0.0 && options.stribeck_velocity_m_s < 1.0,
                      "ModelPlant: stribeck_velocity_m_s in [0, 1) m/s");
  Reset(0.0);
}

void ModelPlant::Reset(double y_m) {
  state_ = RestState(truth_, y_m);
  motion_ = Motion::kStuck;
  spool_V_ = 0.0;
  time_s_ = 0.0;
  sensors_.Reset(state_);
}

Measurement ModelPlant::Measure() {
  Measurement m = sensors_.Sample(time_s_, state_);
  const double half = 0.5 * truth_.geometry.stroke_m;
  if (state_.y_m >= half || state_.y_m <= -half) m.status |= kStatusEndStop;
  return m;
}

void ModelPlant::Advance(double u_V, double duration_s) {
  System system{&params_, truth_.mechanics.dry_friction_N,
                options_.breakaway_ratio * truth_.mechanics.dry_friction_N, u_V,
                truth_.geometry.stroke_m, options_.stribeck_velocity_m_s};
  const double lag = options_.valve_lag_s;
  if (lag > 0.0) {
    // The spool's exact response to the held u, over pieces of at most half the lag, each
    // piece's flows driven by the spool's mean over it (as identify drives its flows).
    const double h_max = std::min(options_.max_step_s, 0.5 * lag);
    const int pieces = std::max(1, static_cast<int>(std::ceil(duration_s / h_max - 1e-9)));
    const double h = duration_s / pieces;
    const double decay = std::exp(-h / lag);
    const double mean_of_offset = lag / h * (1.0 - decay);  // mean of e^(-t/lag) over [0, h]
    for (int i = 0; i < pieces; ++i) {
      const double offset = spool_V_ - u_V;
      system.u_V = u_V + offset * mean_of_offset;
      IntegrateStickSlip(system, h, h, &state_, &motion_);
      spool_V_ = u_V + offset * decay;
    }
  } else {
    IntegrateStickSlip(system, duration_s, options_.max_step_s, &state_, &motion_);
  }
  time_s_ += duration_s;
}

}  // namespace pneumo::model
