// Sampled sensors: Gaussian noise, ADC quantization. Velocity as on the paper's rig: "obtained by
// analog derivation from the position signal", i.e. a band-limited derivative of the continuous
// position, with its own noise, sampled on its own ADC channel (not a difference of the
// quantized position, whose LSB / Ts alone would be ~2 mm/s of noise).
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
  double velocity_cutoff_Hz{40.0};    // bandwidth (first order) of the analog differentiator
  double velocity_noise_m_s{2.0e-4};  // standard deviation at the differentiator's output
  double velocity_span_m_s{2.0};      // full scale of the velocity channel, centred on 0
};

class Sensors {
 public:
  Sensors(const SensorOptions& options, double sample_time_s, std::uint64_t seed);

  // Starts the differentiator at the state's velocity.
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
  double velocity_m_s_{};  // the differentiator's output before noise and ADC
};

}  // namespace pneumo::model
