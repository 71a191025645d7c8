// Sampled sensors: Gaussian noise, ADC quantization, velocity from a filtered derivative of the
// measured position (the paper's rig differentiates its potentiometer signal).
#pragma once

#include <cstdint>
#include <random>

#include "pneumo/model/actuator.hpp"
#include "pneumo/model/measurement.hpp"

namespace pneumo::model {

struct SensorOptions {
  bool ideal{false};                  // true: the exact state, no noise, no quantization
  double position_noise_m{5.0e-6};    // standard deviation
  double pressure_noise_Pa{1.0e3};    // standard deviation
  int adc_bits{16};
  double position_span_m{0.5};        // full scale of the position sensor, centred on y = 0
  double pressure_span_Pa{1.0e6};     // full scale of the pressure sensors, from 0 Pa absolute
  double velocity_cutoff_Hz{40.0};    // first-order low-pass on the position's difference
};

class Sensors {
 public:
  Sensors(const SensorOptions& options, double sample_time_s, std::uint64_t seed);

  // Starts the velocity filter at rest at the state's position.
  void Reset(const State& x);

  // One sample at time t of the true state x. Advances the noise generator.
  Measurement Sample(double t_s, const State& x);

  const SensorOptions& options() const { return options_; }

 private:
  double Quantize(double value, double low, double span) const;

  SensorOptions options_;
  double sample_time_s_;
  double filter_gain_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  double previous_y_m_{};
  double velocity_m_s_{};
};

}  // namespace pneumo::model
