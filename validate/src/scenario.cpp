#include "pneumo/validate/scenario.hpp"

#include "pneumo/model/errors.hpp"
#include "pneumo/rig/virtual_rig.hpp"

namespace pneumo::validate {

std::string ToString(PlantKind kind) { return kind == PlantKind::kModel ? "model" : "rig"; }

model::UncertaintyBox ScaledBox(const model::UncertaintyBox& box, double fraction) {
  PNEUMO_THROW_UNLESS(fraction >= 0.0, "ScaledBox: fraction must be >= 0");
  model::UncertaintyBox b = box;
  b.viscous_rel *= fraction;
  b.dry_friction_rel *= fraction;
  b.phi_rel *= fraction;
  b.psi_rel *= fraction;
  b.mass_rel *= fraction;
  b.dry_friction_rate_N_per_s *= fraction;
  b.phi_abs_kg_per_s *= fraction;
  return b;
}

rig::RigParams ScaledRig(const rig::RigParams& rig, double nominal_mass_kg,
                         const model::Perturbation& p) {
  rig::RigParams r = rig;
  r.mass_kg = nominal_mass_kg * p.mass;
  r.friction.viscous_N_s_per_m *= p.viscous;
  r.friction.coulomb_N *= p.dry_friction;
  r.friction.static_N *= p.dry_friction;
  r.valve_P.sonic_conductance_max_m3_per_s_Pa *= p.psi_P;
  r.valve_N.sonic_conductance_max_m3_per_s_Pa *= p.psi_N;
  r.valve_P.leakage_fraction *= p.phi_P / p.psi_P;
  r.valve_N.leakage_fraction *= p.phi_N / p.psi_N;
  r.valve_P.flow_offset_kg_per_s += p.phi_P_offset_kg_per_s;
  r.valve_N.flow_offset_kg_per_s += p.phi_N_offset_kg_per_s;
  return r;
}

double TrueMass_kg(const Scenario& scenario, const model::Perturbation& p) {
  return scenario.gains.model.mechanics.mass_kg * p.mass;
}

std::unique_ptr<model::Plant> MakePlant(const Scenario& scenario, const model::Perturbation& p,
                                        std::uint64_t sensor_seed) {
  const double Ts = scenario.gains.controller.sample_time_s;
  if (scenario.plant == PlantKind::kModel) {
    // The stiction identify measured (relative to each sample's own Coulomb level) and its lag.
    model::ModelPlantOptions options = model::PlantOptionsOf(scenario.gains.model, Ts);
    options.max_step_s = scenario.model_max_step_s;
    options.seed = sensor_seed;
    return std::make_unique<model::ModelPlant>(model::Perturbed(scenario.gains.model, p), options);
  }
  rig::RigParams params = ScaledRig(scenario.rig, scenario.gains.model.mechanics.mass_kg, p);
  params.sample_time_s = Ts;
  rig::VirtualRigOptions options;
  options.max_step_s = scenario.rig_max_step_s;
  options.seed = sensor_seed;
  return std::make_unique<rig::VirtualRig>(params, options);
}

RunResult RunPoint(const Scenario& scenario, const model::Perturbation& p,
                   std::uint64_t sensor_seed, ClosedLoopSimulator* simulator,
                   model::TwistingLaw* law, Trace* trace) {
  const std::unique_ptr<model::Plant> plant = MakePlant(scenario, p, sensor_seed);
  return simulator->Run(plant.get(), law, trace);
}

}  // namespace pneumo::validate
