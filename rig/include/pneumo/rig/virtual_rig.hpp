// The virtual bench as a model::Plant: ISO 6358 valves with spool lag and leakage, Stribeck
// friction that sticks, inelastic end stops, sampled sensors (model::Sensors: noise, 16-bit
// quantization, filtered-derivative velocity). Deterministic for a seed. Advance() does not
// allocate.
#pragma once

#include <cstdint>

#include "pneumo/model/plant.hpp"
#include "pneumo/model/sensors.hpp"
#include "pneumo/model/stick_slip.hpp"
#include "pneumo/rig/rig_dynamics.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig {

struct VirtualRigOptions {
  double max_step_s{2.5e-4};  // RK4 step between samples (the 2 ms spool lag needs it)
  std::uint64_t seed{1};      // sensor noise
  bool ideal_sensors{false};  // true: Measure() returns the exact state
};

class VirtualRig final : public model::Plant {
 public:
  // Throws std::invalid_argument for a non-positive max_step_s.
  VirtualRig(const RigParams& params, const VirtualRigOptions& options);
  VirtualRig(const VirtualRig&) = delete;
  VirtualRig& operator=(const VirtualRig&) = delete;

  // At rest at y_m (RigRestState), stuck, time 0, sensors' velocity filter restarted. The noise
  // generator is not reseeded: a second experiment on the same rig gets fresh noise.
  void Reset(double y_m) override;
  // Sensors at the current time; status bit 0 (kStatusEndStop) while an end stop is touched.
  // Call once per sample period: the velocity filter assumes params.sample_time_s.
  model::Measurement Measure() override;
  // Holds u_V (saturated at +-u_max of each valve; a non-finite u_V counts as 0) for duration_s
  // (nothing happens for duration_s <= 0). No allocation, no throw.
  void Advance(double u_V, double duration_s) override;
  model::State true_state() const override { return state_.actuator(); }
  double time_s() const override { return time_s_; }

  // The moving mass (e.g. a load added between experiments). Throws for mass <= 0.
  void set_mass_kg(double mass_kg);
  const RigParams& params() const { return params_; }
  const RigState& full_state() const { return state_; }
  model::Motion motion() const { return motion_; }
  bool at_end_stop() const;
  // Sets the whole state directly (tests).
  void set_full_state(const RigState& x, model::Motion motion) {
    state_ = x;
    motion_ = motion;
  }

 private:
  RigParams params_;
  VirtualRigOptions options_;
  model::Sensors sensors_;
  RigState state_{};
  model::Motion motion_{model::Motion::kStuck};
  double time_s_{};
};

}  // namespace pneumo::rig
