// What a validation runs: the gains (law and nominal model), the reference trajectory, the box the
// true plant is drawn from, and the plant that stands for the truth.
//
// Model plant: model::ModelPlant on model::Perturbed(gains.model, p): mass, viscous and dry
// friction, and the flow polynomials phi, psi of each chamber scaled by the factors of p; noisy,
// 16-bit quantized sensors seeded per sample; a stuck carriage breaks loose at
// model::BreakawayRatio(gains.model) times its Coulomb level (the stiction identify measured);
// the valves' spools lag u by model::ValveLag(gains.model), the lag the flows were identified
// through (0 when the model does not say).
// Rig plant: rig::VirtualRig (ISO 6358 valves with spool lag and leakage, Stribeck stick-slip,
// end stops) with its parameters scaled by the same sample (ScaledRig below):
//   mass_kg               = gains.model mass x p.mass (the same true-mass range as the model),
//   friction.viscous      x p.viscous,  friction.coulomb and friction.static x p.dry_friction,
//   valve_X.sonic_conductance_max x p.psi_X   (the conductance that u opens: psi),
//   valve_X leakage conductance   x p.phi_X   (the flow at null: phi), i.e. leakage_fraction
//                                              x p.phi_X / p.psi_X.
// The rig's own geometry, gas, supply and sensors stay as in its parameter file.
#pragma once

#include <cstdint>
#include <memory>

#include "pneumo/model/box.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/model/plant.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/rig/rig_params.hpp"
#include "pneumo/validate/closed_loop.hpp"
#include "pneumo/validate/sampling.hpp"

namespace pneumo::validate {

enum class PlantKind { kModel, kRig };
std::string ToString(PlantKind kind);

struct Scenario {
  model::Gains gains;
  model::Trajectory trajectory;
  model::UncertaintyBox box;      // the box samples are drawn from (already scaled by a fraction)
  PlantKind plant{PlantKind::kModel};
  rig::RigParams rig;             // the rig's nominal parameters (PlantKind::kRig)
  double model_max_step_s{1.0e-3};  // RK4 step of the model plant (its tested accuracy)
  double rig_max_step_s{2.5e-4};    // RK4 step of the rig (its spool lag needs it)
  MetricsOptions metrics;
};

// The box scaled by `fraction` (every relative bound times fraction; the friction rate too).
model::UncertaintyBox ScaledBox(const model::UncertaintyBox& box, double fraction);

// The rig's parameters for factors p (see the header comment).
rig::RigParams ScaledRig(const rig::RigParams& rig, double nominal_mass_kg,
                         const model::Perturbation& p);

// The true plant of one sample, sensors seeded with `sensor_seed`.
std::unique_ptr<model::Plant> MakePlant(const Scenario& scenario, const model::Perturbation& p,
                                        std::uint64_t sensor_seed);

// The true moving mass of a sample [kg].
double TrueMass_kg(const Scenario& scenario, const model::Perturbation& p);

// One closed-loop run of `p`, using the caller's simulator and law (reused across runs).
RunResult RunPoint(const Scenario& scenario, const model::Perturbation& p,
                   std::uint64_t sensor_seed, ClosedLoopSimulator* simulator,
                   model::TwistingLaw* law, Trace* trace = nullptr);

}  // namespace pneumo::validate
