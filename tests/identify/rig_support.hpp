// Data for the identify tests from the virtual rig (richer physics than eq. 1-4: ISO 6358 valves
// with spool lag, Stribeck friction, sensor noise and quantization), and the comparisons the
// recovery tests make against the rig's own parameters.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "pneumo/identify/identify.hpp"
#include "pneumo/model/actuator.hpp"
#include "pneumo/model/params.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/iso_valve.hpp"

namespace pneumo::test {

// A closed-loop tracking log of `params` at `mass_kg` whose `mass_kg` metadata (the prior) is
// `prior_factor` times the truth.
inline identify::NamedLog RigTrackingLog(rig::RigParams params, double mass_kg,
                                         double prior_factor, double duration_s,
                                         std::uint64_t seed, double amplitude_m = 0.2) {
  params.mass_kg = mass_kg;
  rig::TrackingExperimentOptions o;
  o.duration_s = duration_s;
  o.seed = seed;
  o.reference.amplitude_m = amplitude_m;
  model::RigLog log = rig::RecordTrackingExperiment(params, o);
  log.mass_kg = prior_factor * mass_kg;
  return {"rig_" + std::to_string(static_cast<int>(mass_kg)) + "kg_seed" + std::to_string(seed),
          std::move(log), ""};
}

// Which valves a bench file exists for.
enum class Benched { kBoth, kPOnly, kNone };

// Flow-bench files of the rig's valves (seeds 11 and 12), up to `pressure_max_Pa` when given.
inline std::vector<identify::NamedFlow> RigFlowBench(const rig::RigParams& params,
                                                     Benched which = Benched::kBoth,
                                                     double pressure_max_Pa = 0.0) {
  std::vector<identify::NamedFlow> out;
  for (const rig::Chamber c : {rig::Chamber::kP, rig::Chamber::kN}) {
    if (which == Benched::kNone || (which == Benched::kPOnly && c == rig::Chamber::kN)) continue;
    rig::FlowBenchOptions o;
    o.seed = c == rig::Chamber::kP ? 11 : 12;
    if (pressure_max_Pa > 0.0) o.pressure_max_Pa = pressure_max_Pa;
    out.push_back({c == rig::Chamber::kP ? "bench_P" : "bench_N",
                   rig::RecordFlowBench(params, c, o),
                   c == rig::Chamber::kP ? identify::FlowChamber::kP : identify::FlowChamber::kN,
                   ""});
  }
  return out;
}

// A first guess that is deliberately off: the datasheet model's geometry and gas constants (taken
// as measured), but k, friction, mass and flow gains wrong by tens of percent.
inline model::Model PerturbedInitial(const rig::RigParams& params) {
  model::Model m = rig::NominalModelOf(params);
  m.gas.polytropic_k = 1.35;
  m.mechanics.mass_kg *= 1.4;
  m.mechanics.viscous_N_s_per_m *= 1.6;
  m.mechanics.dry_friction_N *= 0.5;
  for (model::ChamberFlow* f : {&m.flow.P, &m.flow.N}) {
    for (double& c : f->phi_kg_per_s) c *= 0.8;
    for (double& c : f->psi_pos_kg_per_s_V) c *= 1.25;
    for (double& c : f->psi_neg_kg_per_s_V) c *= 0.8;
  }
  m.fit = {};
  return m;
}

// Pressures the logs visit in one chamber.
struct PressureRange {
  double lo_Pa{1e300}, hi_Pa{-1e300};
};
inline PressureRange VisitedPressures(const std::vector<identify::NamedLog>& logs,
                                      rig::Chamber chamber) {
  PressureRange r;
  for (const auto& l : logs) {
    const auto& p = chamber == rig::Chamber::kP ? l.log.p_P_Pa : l.log.p_N_Pa;
    r.lo_Pa = std::min(r.lo_Pa, *std::min_element(p.begin(), p.end()));
    r.hi_Pa = std::max(r.hi_Pa, *std::max_element(p.begin(), p.end()));
  }
  return r;
}

// Largest |phi_fit(p) - q_rig(0, p)| over 41 pressures of `range` in one chamber [kg/s]: the
// fitted leakage's error against the rig's true flow at null.
inline double NullFlowErrorKgPerS(const model::ChamberFlow& fit, const rig::RigParams& params,
                                  rig::Chamber chamber, const PressureRange& range) {
  const model::FlowPolynomialsT<double> f{fit.phi_kg_per_s, fit.psi_pos_kg_per_s_V,
                                          fit.psi_neg_kg_per_s_V};
  double err = 0.0;
  for (int i = 0; i <= 40; ++i) {
    const double p = range.lo_Pa + (range.hi_Pa - range.lo_Pa) * i / 40.0;
    err = std::max(err, std::abs(model::MassFlow(f, 0.0, p) -
                                 rig::ChamberMassFlow(params, chamber, 0.0, p)));
  }
  return err;
}

// |q_model(w, p) - q_rig(w, p)| over p in the range (41 points) and w in
// {-u_max, -u_max/2, -u_max/5, 0, u_max/5, u_max/2, u_max}, relative to the largest |q_rig| there:
// the identified static characteristic against the rig's true (ISO 6358, settled spool) one.
// `max_rel` is the largest; `rms_rel` the RMS (the fit as a whole, where the maximum picks the
// one point the polynomial form misses most).
struct FlowErrors {
  double max_rel{}, rms_rel{};
};
inline FlowErrors StaticFlowErrors(const model::ChamberFlow& fit, const rig::RigParams& params,
                                   rig::Chamber chamber, const PressureRange& range) {
  const model::FlowPolynomialsT<double> f{fit.phi_kg_per_s, fit.psi_pos_kg_per_s_V,
                                          fit.psi_neg_kg_per_s_V};
  const double u_max = rig::ValveOf(params, chamber).u_max_V;
  double err = 0.0, sum = 0.0, scale = 0.0;
  int n = 0;
  for (double w_rel : {-1.0, -0.5, -0.2, 0.0, 0.2, 0.5, 1.0})
    for (int i = 0; i <= 40; ++i, ++n) {
      const double p = range.lo_Pa + (range.hi_Pa - range.lo_Pa) * i / 40.0;
      const double truth = rig::ChamberMassFlow(params, chamber, w_rel * u_max, p);
      const double e = std::abs(model::MassFlow(f, w_rel * u_max, p) - truth);
      err = std::max(err, e);
      sum += e * e;
      scale = std::max(scale, std::abs(truth));
    }
  return {err / scale, std::sqrt(sum / n) / scale};
}
inline double StaticFlowError(const model::ChamberFlow& fit, const rig::RigParams& params,
                              rig::Chamber chamber, const PressureRange& range) {
  return StaticFlowErrors(fit, params, chamber, range).max_rel;
}
inline double StaticFlowRmsError(const model::ChamberFlow& fit, const rig::RigParams& params,
                                 rig::Chamber chamber, const PressureRange& range) {
  return StaticFlowErrors(fit, params, chamber, range).rms_rel;
}

}  // namespace pneumo::test
