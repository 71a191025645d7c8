#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "pneumo/model/errors.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/random.hpp"
#include "pneumo/rig/virtual_rig.hpp"

namespace pneumo::rig {
namespace {

// Rounds to 1/scale; dividing by the exact integer scale gives the double nearest the decimal,
// which the log writer then prints in its shortest form.
double RoundTo(double value, double scale) { return std::round(value * scale) / scale; }


std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

// 16-bit maximal-length Galois LFSR, x^16 + x^14 + x^13 + x^11 + 1 (period 65535).
class Prbs {
 public:
  explicit Prbs(std::uint64_t seed) : state_(static_cast<std::uint16_t>(seed & 0xFFFFu)) {
    if (state_ == 0) state_ = 0xACE1u;
  }
  bool Next() {
    const bool bit = (state_ & 1u) != 0;
    state_ = static_cast<std::uint16_t>(state_ >> 1);
    if (bit) state_ ^= 0xB400u;
    return bit;
  }

 private:
  std::uint16_t state_;
};

}  // namespace

TrackingExperimentOptions HoldsExperiment(double duration_s, double dither_V, double hold_s,
                                          double sample_time_s, std::uint64_t seed) {
  PNEUMO_THROW_UNLESS(hold_s > 0.0 && sample_time_s > 0.0,
                      "HoldsExperiment: hold_s and sample_time_s must be > 0");
  TrackingExperimentOptions o;
  o.duration_s = duration_s;
  o.prbs_amplitude_V = dither_V;
  o.dither = Dither::kRandomLevel;
  o.prbs_clock_samples = std::max(1, static_cast<int>(std::lround(hold_s / sample_time_s)));
  o.reference.hold_min_s = 1.0;
  o.reference.hold_max_s = 3.0;
  o.seed = seed;
  o.name = "holds";
  return o;
}

model::RigLog RecordTrackingExperiment(const RigParams& params,
                                       const TrackingExperimentOptions& options) {
  PNEUMO_THROW_UNLESS(options.duration_s > 0.0, "RecordTrackingExperiment: duration_s must be > 0");
  PNEUMO_THROW_UNLESS(options.prbs_clock_samples >= 1,
                      "RecordTrackingExperiment: prbs_clock_samples must be >= 1");
  PNEUMO_THROW_UNLESS(options.u_max_V > 0.0, "RecordTrackingExperiment: u_max_V must be > 0");
  PNEUMO_THROW_UNLESS(options.chirp_s >= 0.0 && options.chirp_s < options.duration_s,
                      "RecordTrackingExperiment: chirp_s must be in [0, duration_s)");

  RandomReferenceOptions reference_options = options.reference;
  reference_options.duration_s = options.duration_s - options.chirp_s;
  const model::Trajectory reference = RandomReference(reference_options, options.seed);
  const double chirp_start_s = options.duration_s - options.chirp_s;
  const double chirp_centre_m = reference.At(chirp_start_s).y_m;
  if (options.chirp_s > 0.0) {
    PNEUMO_THROW_UNLESS(options.chirp_amplitude_m >= 0.0 && std::isfinite(options.chirp_amplitude_m),
                        "RecordTrackingExperiment: the chirp amplitude must be finite and >= 0 m");
    // The chirp swings about where the moves end: it must stay inside the stroke (y = 0 mid-way).
    char what[200];
    std::snprintf(what, sizeof what,
                  "RecordTrackingExperiment: the chirp (%.4g m about %.4g m) leaves the %.4g m "
                  "stroke",
                  options.chirp_amplitude_m, chirp_centre_m, params.geometry.stroke_m);
    PNEUMO_THROW_UNLESS(std::abs(chirp_centre_m) + options.chirp_amplitude_m < 0.5 * params.geometry.stroke_m,
                        what);
  }
  const auto reference_at = [&](double t) {
    if (options.chirp_s <= 0.0 || t < chirp_start_s) return reference.At(t).y_m;
    const double tau = t - chirp_start_s;
    const double cycles = options.chirp_f0_Hz * tau + (options.chirp_f1_Hz - options.chirp_f0_Hz) *
                                                          tau * tau / (2.0 * options.chirp_s);
    return chirp_centre_m + options.chirp_amplitude_m * std::sin(2.0 * M_PI * cycles);
  };

  VirtualRig rig(params,
                 {.max_step_s = options.max_step_s,
                  .seed = DeriveSeed(options.seed, kSensorStream),
                  .ideal_sensors = false});
  rig.Reset(reference.initial_position_m());
  Prbs prbs(DeriveSeed(options.seed, kPrbsStream));
  std::mt19937_64 levels(DeriveSeed(options.seed, kPrbsStream));

  const double ts = params.sample_time_s;
  const auto samples = static_cast<std::size_t>(std::llround(options.duration_s / ts));
  model::RigLog log;
  for (auto* column :
       {&log.t_s, &log.u_V, &log.p_P_Pa, &log.p_N_Pa, &log.y_m, &log.v_m_s, &log.y_ref_m}) {
    column->reserve(samples);
  }

  // t = k ts, formed so that a decimal sample time gives decimal times (k * 0.004 in floating
  // point is not always the double nearest to the decimal k * 4 ms).
  const double ts_ns = std::round(ts * 1e9);
  const bool decimal_ts = std::abs(ts_ns - ts * 1e9) < 1e-6 && ts_ns >= 1.0;
  double excitation_V = 0.0;
  std::size_t end_stop_samples = 0;
  for (std::size_t k = 0; k < samples; ++k) {
    const double t =
        decimal_ts ? static_cast<double>(k) * ts_ns / 1e9 : static_cast<double>(k) * ts;
    // The rig's logger records at fixed resolutions (as a DAQ logger would): what the
    // controller sees and applies is exactly what the log holds, and the files stay small.
    model::Measurement m = rig.Measure();
    m.p_P_Pa = RoundTo(m.p_P_Pa, 1.0);
    m.p_N_Pa = RoundTo(m.p_N_Pa, 1.0);
    m.y_m = RoundTo(m.y_m, 1e7);
    m.v_m_s = RoundTo(m.v_m_s, 1e6);
    if ((m.status & model::kStatusEndStop) != 0) ++end_stop_samples;
    const double y_ref = reference_at(t);
    if (k % static_cast<std::size_t>(options.prbs_clock_samples) == 0) {
      excitation_V = options.dither == Dither::kRandomLevel
                         ? Uniform(&levels, -options.prbs_amplitude_V, options.prbs_amplitude_V)
                     : prbs.Next() ? options.prbs_amplitude_V
                                   : -options.prbs_amplitude_V;
    }
    const double u = RoundTo(
        std::clamp(
            options.kp_V_per_m * (y_ref - m.y_m) - options.kd_V_s_per_m * m.v_m_s + excitation_V,
            -options.u_max_V,
            options.u_max_V),
        1e4);
    log.t_s.push_back(t);
    log.u_V.push_back(u);
    log.p_P_Pa.push_back(m.p_P_Pa);
    log.p_N_Pa.push_back(m.p_N_Pa);
    log.y_m.push_back(m.y_m);
    log.v_m_s.push_back(m.v_m_s);
    log.y_ref_m.push_back(RoundTo(y_ref, 1e7));
    rig.Advance(u, ts);
  }

  log.rig = kRigName;
  log.mass_kg = params.mass_kg;
  log.supply_pressure_Pa = params.supply_pressure_Pa;
  log.exhaust_pressure_Pa = params.exhaust_pressure_Pa;
  log.temperature_K = params.gas.temperature_K;
  log.sample_time_s = ts;
  log.metadata = {
      {"experiment", options.name},
      {"seed", std::to_string(options.seed)},
      {"controller", options.dither == Dither::kRandomLevel
                         ? "u = sat(kp (y_ref - y) - kd v + d), d uniform in +-prbs_amplitude_V"
                         : "u = sat(kp (y_ref - y) - kd v + prbs)"},
      {"dither", options.dither == Dither::kRandomLevel ? "random_level" : "prbs"},
      {"kp_V_per_m", Number(options.kp_V_per_m)},
      {"kd_V_s_per_m", Number(options.kd_V_s_per_m)},
      {"prbs_amplitude_V", Number(options.prbs_amplitude_V)},
      {"prbs_clock_samples", std::to_string(options.prbs_clock_samples)},
      {"end_stop_samples", std::to_string(end_stop_samples)},
  };
  if (options.chirp_s > 0.0) {
    log.metadata.push_back({"chirp_s", Number(options.chirp_s)});
    log.metadata.push_back({"chirp_amplitude_m", Number(options.chirp_amplitude_m)});
    log.metadata.push_back({"chirp_Hz", Number(options.chirp_f0_Hz) + "-" + Number(options.chirp_f1_Hz)});
  }
  return log;
}

}  // namespace pneumo::rig
