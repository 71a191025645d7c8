// What a closed loop drives: the nominal model with perturbed parameters, or the virtual rig.
#pragma once

#include "pneumo/model/actuator.hpp"
#include "pneumo/model/measurement.hpp"

namespace pneumo::model {

class Plant {
 public:
  virtual ~Plant() = default;
  // Puts the plant at rest at `y_m` with balanced pressures, time 0, and resets its sensors.
  virtual void Reset(double y_m) = 0;
  // Samples the sensors at the current time.
  virtual Measurement Measure() = 0;
  // Holds `u_V` for `duration_s` (zero-order hold) and advances time.
  virtual void Advance(double u_V, double duration_s) = 0;
  // The true state, for metrics and tests.
  virtual State true_state() const = 0;
  virtual double time_s() const = 0;
};

}  // namespace pneumo::model
