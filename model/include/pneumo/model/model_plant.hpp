// The plant of eq. 1-4 itself, with a "true" parameter set (usually the nominal model perturbed
// inside a box), Coulomb friction that sticks, and the sampled sensors.
#pragma once

#include <cstdint>

#include "pneumo/model/params.hpp"
#include "pneumo/model/plant.hpp"
#include "pneumo/model/sensors.hpp"
#include "pneumo/model/stick_slip.hpp"

namespace pneumo::model {

// A state at rest at y with S_P p_P - S_N p_N = F_ext and (p_P + p_N) / 2 halfway between the
// exhaust and supply pressures.
State RestState(const Model& model, double y_m);

struct ModelPlantOptions {
  double sample_time_s{0.004};
  double max_step_s{1.0e-3};  // RK4 step between samples (accuracy: see tests/model)
  SensorOptions sensors;
  std::uint64_t seed{1};
  // Stiction: the force that breaks a stuck carriage loose, as a multiple (>= 1) of the truth's
  // Coulomb level. Real cylinders stick harder than they slide (the virtual rig: 30 N / 20 N).
  double breakaway_ratio{1.0};
  // First-order lag of the valves' spools [s]: the flow functions see the spool x, with
  // dx/dt = (u - x) / lag, not u (0: u itself). Identify's flows are static functions of x
  // when it put the logs' u through a lag (ValveLag), and so is a servovalve on a rig.
  double valve_lag_s{0.0};
  // Stribeck friction: sliding at speed |v| the friction is F_c (1 + (breakaway_ratio - 1)
  // exp(-(v / v_s)^2)), falling from the breakaway force to the Coulomb level F_c; 0: F_c at
  // every speed. Identify fits v_s to the friction the logs show (StribeckVelocity).
  double stribeck_velocity_m_s{0.0};
};

// The stiction a model's identification measured: fit.breakaway_friction_N / dry_friction_N
// (identify writes it from the holding force the logs show while the carriage is stuck), at
// least 1; 1 when the model does not say.
double BreakawayRatio(const Model& model);

// The spool lag a model's flows were identified through: fit.valve_lag.lag_s (identify writes
// it, estimated or given), 0 when the model does not say. Throws std::invalid_argument for a
// value that is not a lag in [0, 0.1] s.
double ValveLag(const Model& model);

// The Stribeck velocity identify fitted to the sliding friction the logs show
// (fit.friction_rate.stribeck_velocity_m_s), 0 when the model does not say. Throws
// std::invalid_argument for a value that is not a positive speed under 1 m/s.
double StribeckVelocity(const Model& model);

// The plant a model describes, as validate, simulate and Python's simulate run it: sampled at
// sample_time_s, the position sensor spanning the stroke, with the stiction (BreakawayRatio)
// and the spool lag (ValveLag) the model's identification measured. Stribeck friction stays off
// (stribeck_velocity_m_s 0): README, identify, on why it is not yet the default.
ModelPlantOptions PlantOptionsOf(const Model& model, double sample_time_s);

class ModelPlant final : public Plant {
 public:
  ModelPlant(const Model& truth, const ModelPlantOptions& options);
  ModelPlant(const ModelPlant&) = delete;  // params_ views truth_
  ModelPlant& operator=(const ModelPlant&) = delete;

  void Reset(double y_m) override;
  Measurement Measure() override;
  void Advance(double u_V, double duration_s) override;
  State true_state() const override { return state_; }
  double time_s() const override { return time_s_; }
  Motion motion() const { return motion_; }
  // Sets the true state directly (tests).
  void set_state(const State& x, Motion motion) { state_ = x; motion_ = motion; }

  // The hybrid system seen by IntegrateStickSlip, with the input held at u_V.
  struct System {
    using State = model::State;
    const ActuatorParams<double>* params;
    double dry_friction_N;
    double breakaway_N;
    double u_V;
    double stroke_m;
    double stribeck_velocity_m_s{0.0};  // 0: the Coulomb level at every speed
    State Rate(const State& x, Motion motion) const;
    double DriveForce(const State& x) const { return model::DriveForce(*params, x); }
    double BreakawayForce(const State&) const { return breakaway_N; }
    double lower_stop_m() const { return -0.5 * stroke_m; }
    double upper_stop_m() const { return 0.5 * stroke_m; }
  };

 private:
  Model truth_;
  ActuatorParams<double> params_;
  ModelPlantOptions options_;
  Sensors sensors_;
  State state_{};
  double spool_V_{};  // the spool's position, in volts of u (valve_lag_s > 0)
  Motion motion_{Motion::kStuck};
  double time_s_{};
};

}  // namespace pneumo::model
