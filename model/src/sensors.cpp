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
  velocity_m_s_ = x.v_m_s;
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
  // The differentiator's first-order lag, stepped once per sample on the true velocity.
  velocity_m_s_ += filter_gain_ * (x.v_m_s - velocity_m_s_);
  m.v_m_s = Quantize(velocity_m_s_ + options_.velocity_noise_m_s * unit_normal_(rng_),
                     -0.5 * options_.velocity_span_m_s, options_.velocity_span_m_s);
  return m;
}

}  // namespace pneumo::model
