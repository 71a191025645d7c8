// Experiments on the virtual bench that produce the files the pipeline starts from: tracking
// logs (`pneumo.log/1`), flow-bench sweeps (`pneumo.flow/1`) and a "datasheet" nominal model
// (`pneumo.model/1`). All are deterministic for a seed.
#pragma once

#include <cstdint>
#include <string>

#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/params.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/rig/iso_valve.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig {

inline constexpr const char* kRigName = "pneumo virtual rig (ISO 6358 valves, Stribeck friction)";

// A random reference: from 0, a hold, then quintic moves to targets uniform in
// [-amplitude, +amplitude], durations uniform in [move_min_s, move_max_s] (lengthened when needed
// so that the peak speed 15 D / (8 T) stays <= peak_velocity_m_s), each followed by a hold of
// uniform duration in [hold_min_s, hold_max_s], until `duration_s` is covered.
struct RandomReferenceOptions {
  double duration_s{30.0};
  double amplitude_m{0.2};
  double move_min_s{0.4};
  double move_max_s{2.0};
  double hold_min_s{0.2};
  double hold_max_s{1.0};
  double peak_velocity_m_s{0.6};
  double initial_hold_s{0.5};
};
model::Trajectory RandomReference(const RandomReferenceOptions& options, std::uint64_t seed);

// u = sat(Kp (y_ref - y_meas) - Kd v_meas + d). Dither kPrbs: d = +-A from a 16-bit maximal
// LFSR (x^16 + x^14 + x^13 + x^11 + 1) held for `prbs_clock_samples` samples. kRandomLevel: d
// uniform in [-A, A] held for `prbs_clock_samples` samples, so small |u| is visited as often
// as large (with long reference holds, the near-null valve flow; `pneumo-rig record
// --experiment holds`).
enum class Dither { kPrbs, kRandomLevel };
struct TrackingExperimentOptions {
  double duration_s{30.0};
  double prbs_amplitude_V{1.5};
  int prbs_clock_samples{3};
  Dither dither{Dither::kPrbs};
  // Kp 50 V/m with Kd 10 V s/m is stable over 17-47 kg (Kd 2 is not at 47 kg: the pneumatic
  // resonance, ~1.2 Hz there, needs the velocity term) and tracks within ~4 cm rms.
  double kp_V_per_m{50.0};
  double kd_V_s_per_m{10.0};
  double u_max_V{10.0};
  std::uint64_t seed{1};             // reference, PRBS and sensor noise
  double max_step_s{2.5e-4};         // integration step of the rig
  RandomReferenceOptions reference;  // its duration_s is replaced by duration_s above
  // The last chirp_s of the log track a linear chirp about where the random reference ends:
  // y_end + chirp_amplitude_m sin(2 pi (f0 tau + (f1 - f0) tau^2 / (2 chirp_s))), f0 to f1 Hz
  // (a held-out experiment of another kind than the fitting logs' moves). 0: none.
  double chirp_s{0.0};
  double chirp_amplitude_m{0.05};
  double chirp_f0_Hz{0.2};
  double chirp_f1_Hz{3.0};
  std::string name{"tracking"};      // the log's `experiment` metadata
};

// The experiment that covers the near-null valve flow (`pneumo-rig record --experiment holds`):
// the tracking loop with a random-level dither uniform in +-dither_V held hold_s (rounded to
// samples of sample_time_s), and reference holds of 1-3 s between the moves, where the P
// controller sits near u = 0 and |u| stays within about dither_V.
TrackingExperimentOptions HoldsExperiment(double duration_s, double dither_V, double hold_s,
                                          double sample_time_s, std::uint64_t seed);

// Runs the loop at params.sample_time_s from rest at y = 0. Columns t,u,p_P,p_N,y,v,y_ref (u as
// applied, after saturation); metadata rig, mass_kg (the rig's mass), pressures, temperature,
// sample_time_s, and experiment, seed, dither, prbs_amplitude_V, kp_V_per_m, kd_V_s_per_m.
model::RigLog RecordTrackingExperiment(const RigParams& params,
                                       const TrackingExperimentOptions& options);

struct FlowBenchOptions {
  int input_count{21};     // u evenly over [-u_max, u_max]
  int pressure_count{13};  // p evenly over [p_min, p_max]
  double pressure_min_Pa{1.1e5};
  double pressure_max_Pa{6.9e5};
  double relative_noise{0.005};  // multiplicative: qm (1 + relative_noise N(0, 1))
  std::uint64_t seed{1};
};

// The static characteristic of one valve: mass flow into a chamber held at p with the spool
// settled at the valve's own input w (w = u for P, w = -u for N; the file's u column is w, as
// its metadata says). Positive qm enters the chamber.
model::FlowMeasurements RecordFlowBench(const RigParams& params,
                                        Chamber chamber,
                                        const FlowBenchOptions& options);

// The "datasheet" model of the rig: its geometry, gas, mass, viscous = friction.viscous,
// dry = friction.coulomb, F_ext = p_atm (S_P - S_N), and, per chamber, degree-5 least-squares
// fits (p in bar, 121 points over [1, 7] bar) of phi(p) = q(0, p),
// psi_pos(p) = (q(u_max, p) - phi(p)) / u_max and psi_neg(p) = (phi(p) - q(-u_max, p)) / u_max.
// The fit's largest errors are reported under "fit".
model::Model NominalModelOf(const RigParams& params);

}  // namespace pneumo::rig
