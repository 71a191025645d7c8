#include "pneumo/rig/virtual_rig.hpp"

#include <cmath>
#include <stdexcept>

#include "pneumo/model/errors.hpp"
#include "pneumo/model/measurement.hpp"

namespace pneumo::rig {
namespace {

model::SensorOptions SensorOptionsOf(const RigParams& params, const VirtualRigOptions& options) {
  model::SensorOptions sensors = params.sensors;
  sensors.ideal = sensors.ideal || options.ideal_sensors;
  return sensors;
}

}  // namespace

VirtualRig::VirtualRig(const RigParams& params, const VirtualRigOptions& options)
    : params_(params),
      options_(options),
      sensors_(SensorOptionsOf(params, options), params.sample_time_s, options.seed) {
  PNEUMO_THROW_UNLESS(options.max_step_s > 0.0, "VirtualRig: max_step_s must be positive");
  Reset(0.0);
}

void VirtualRig::Reset(double y_m) {
  state_ = RigRestState(params_, y_m);
  motion_ = model::Motion::kStuck;
  time_s_ = 0.0;
  sensors_.Reset(state_.actuator());
}

bool VirtualRig::at_end_stop() const {
  const double stop = params_.upper_stop_m();
  return state_.y_m >= stop || state_.y_m <= -stop;
}

model::Measurement VirtualRig::Measure() {
  model::Measurement m = sensors_.Sample(time_s_, state_.actuator());
  if (at_end_stop()) m.status |= model::kStatusEndStop;
  return m;
}

void VirtualRig::Advance(double u_V, double duration_s) {
  if (!(duration_s > 0.0)) return;
  // A non-finite command puts the valves to null, as a real valve amplifier's fault input would.
  const RigSystem system{&params_, std::isfinite(u_V) ? u_V : 0.0};
  model::IntegrateStickSlip(system, duration_s, options_.max_step_s, &state_, &motion_);
  time_s_ += duration_s;
}

void VirtualRig::set_mass_kg(double mass_kg) {
  PNEUMO_THROW_UNLESS(mass_kg > 0.0, "VirtualRig::set_mass_kg: mass must be positive");
  params_.mass_kg = mass_kg;
}

}  // namespace pneumo::rig
