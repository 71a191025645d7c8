#include <cstdio>
#include <random>
#include <string>

#include "pneumo/model/errors.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/random.hpp"

namespace pneumo::rig {
namespace {

std::string RelativeNoiseText(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

}  // namespace

model::FlowMeasurements RecordFlowBench(const RigParams& params,
                                        Chamber chamber,
                                        const FlowBenchOptions& options) {
  PNEUMO_THROW_UNLESS(options.input_count >= 2 && options.pressure_count >= 2,
                      "RecordFlowBench: need at least two inputs and two pressures");
  PNEUMO_THROW_UNLESS(
      options.pressure_min_Pa > 0.0 && options.pressure_max_Pa > options.pressure_min_Pa,
      "RecordFlowBench: bad pressure range");
  PNEUMO_THROW_UNLESS(options.relative_noise >= 0.0, "RecordFlowBench: negative noise");

  const ValveParams& valve = ValveOf(params, chamber);
  std::mt19937_64 rng(
      DeriveSeed(options.seed, chamber == Chamber::kP ? kFlowBenchStreamP : kFlowBenchStreamN));
  std::normal_distribution<double> unit_normal(0.0, 1.0);

  model::FlowMeasurements flow;
  const int n_u = options.input_count;
  const int n_p = options.pressure_count;
  for (int i = 0; i < n_u; ++i) {
    // The spool has settled at the valve's own input w.
    const double w = valve.u_max_V * (-1.0 + 2.0 * i / (n_u - 1));
    for (int j = 0; j < n_p; ++j) {
      const double p = options.pressure_min_Pa +
                       (options.pressure_max_Pa - options.pressure_min_Pa) * j / (n_p - 1);
      const double q = ChamberMassFlow(params, chamber, w, p);
      flow.u_V.push_back(w);
      flow.p_Pa.push_back(p);
      flow.qm_kg_per_s.push_back(q * (1.0 + options.relative_noise * unit_normal(rng)));
    }
  }
  flow.supply_pressure_Pa = params.supply_pressure_Pa;
  flow.exhaust_pressure_Pa = params.exhaust_pressure_Pa;
  flow.temperature_K = params.gas.temperature_K;
  flow.metadata = {
      {"rig", kRigName},
      {"valve", chamber == Chamber::kP ? "P" : "N"},
      {"input",
       chamber == Chamber::kP ? "valve's own input w (P valve receives u)"
                              : "valve's own input w (N valve receives -u)"},
      {"experiment", "flow bench, static, spool settled"},
      {"seed", std::to_string(options.seed)},
      {"relative_noise", RelativeNoiseText(options.relative_noise)},
  };
  return flow;
}

}  // namespace pneumo::rig
