#include "pneumo/model/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pneumo::model {

Sensors::Sensors(const SensorOptions& options, double sample_time_s, std::uint64_t seed)
    : options_(options),
      sample_time_s_(sample_time_s),
      // Exact discretization of a first-order low-pass at the sample time.
      filter_gain_(1.0 - std::exp(-2.0 * std::numbers::pi * options.velocity_cutoff_Hz * sample_time_s)),
      rng_(seed) {}

void Sensors::Reset(const State& x) {
  previous_y_m_ = options_.ideal ? x.y_m
                                 : Quantize(x.y_m, -0.5 * options_.position_span_m,
                                            options_.position_span_m);
  velocity_m_s_ = 0.0;
}

double Sensors::Quantize(double value, double low, double span) const {
  const double levels = std::ldexp(1.0, options_.adc_bits) - 1.0;
  const double lsb = span / levels;
  const double code = std::clamp(std::round((value - low) / lsb), 0.0, levels);
  return low + code * lsb;
}

Measurement Sensors::Sample(double t_s, const State& x) {
  Measurement m;
  m.t_s = t_s;
  if (options_.ideal) {
    m.p_P_Pa = x.p_P_Pa;
    m.p_N_Pa = x.p_N_Pa;
    m.y_m = x.y_m;
    m.v_m_s = x.v_m_s;
    return m;
  }
  const double y_low = -0.5 * options_.position_span_m;
  m.y_m = Quantize(x.y_m + options_.position_noise_m * unit_normal_(rng_), y_low,
                   options_.position_span_m);
  m.p_P_Pa = Quantize(x.p_P_Pa + options_.pressure_noise_Pa * unit_normal_(rng_), 0.0,
                      options_.pressure_span_Pa);
  m.p_N_Pa = Quantize(x.p_N_Pa + options_.pressure_noise_Pa * unit_normal_(rng_), 0.0,
                      options_.pressure_span_Pa);
  velocity_m_s_ += filter_gain_ * ((m.y_m - previous_y_m_) / sample_time_s_ - velocity_m_s_);
  previous_y_m_ = m.y_m;
  m.v_m_s = velocity_m_s_;
  return m;
}

}  // namespace pneumo::model
