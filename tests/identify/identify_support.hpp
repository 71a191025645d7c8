// Data for the identify tests: closed-loop logs of the model itself (ModelPlant) and helpers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "pneumo/model/log_io.hpp"
#include "pneumo/model/model_plant.hpp"

namespace pneumo::test {

// u = sat(kp (y_ref - y) - kd v + prbs) on a sum of sines within +-0.3 stroke, PRBS +-amplitude
// from a 16-bit LFSR held 3 samples: every sign of u and a wide range of pressures.
inline model::RigLog ModelLog(const model::Model& truth, double duration_s, double mass_prior_kg,
                              bool ideal, std::uint64_t seed = 1, double prbs_V = 2.0,
                              double sample_time_s = 0.004) {
  model::ModelPlantOptions o;
  o.sample_time_s = sample_time_s;
  o.sensors.ideal = ideal;
  o.sensors.position_span_m = truth.geometry.stroke_m;
  o.seed = seed;
  model::ModelPlant plant(truth, o);
  plant.Reset(0.0);
  model::RigLog log;
  log.mass_kg = mass_prior_kg;
  log.supply_pressure_Pa = truth.supply_pressure_Pa;
  log.exhaust_pressure_Pa = truth.exhaust_pressure_Pa;
  log.temperature_K = truth.gas.temperature_K;
  log.sample_time_s = sample_time_s;
  const double A = 0.3 * truth.geometry.stroke_m;
  std::uint16_t lfsr = static_cast<std::uint16_t>(0xACE1u ^ seed);
  double prbs = prbs_V;
  const auto n = static_cast<int>(std::lround(duration_s / sample_time_s));
  for (int i = 0; i < n; ++i) {
    const double t = i * sample_time_s;
    const model::Measurement m = plant.Measure();
    const double y_ref = A * (0.6 * std::sin(2.0 * M_PI * 0.31 * t) + 0.4 * std::sin(2.0 * M_PI * 0.83 * t + 1.0));
    if (i % 3 == 0) {
      const unsigned bit = ((lfsr >> 0) ^ (lfsr >> 2) ^ (lfsr >> 3) ^ (lfsr >> 5)) & 1u;
      lfsr = static_cast<std::uint16_t>((lfsr >> 1) | (bit << 15));
      prbs = (lfsr & 1u) ? prbs_V : -prbs_V;
    }
    const double kp = 50.0 * 0.5 / truth.geometry.stroke_m;
    const double u = std::clamp(kp * (y_ref - m.y_m) - 10.0 * m.v_m_s + prbs, -10.0, 10.0);
    log.t_s.push_back(t);
    log.u_V.push_back(u);
    log.p_P_Pa.push_back(m.p_P_Pa);
    log.p_N_Pa.push_back(m.p_N_Pa);
    log.y_m.push_back(m.y_m);
    log.v_m_s.push_back(m.v_m_s);
    plant.Advance(u, sample_time_s);
  }
  return log;
}

}  // namespace pneumo::test
