// The uncertainty box of Table I (`pneumo.box/1`) and one point inside it.
#pragma once

#include "pneumo/model/params.hpp"

namespace pneumo::model {

// Relative bounds: the true value lies in [(1 - r) x, (1 + r) x] of the nominal x.
struct UncertaintyBox {
  double viscous_rel{0.20};
  double dry_friction_rel{0.90};
  double phi_rel{0.15};
  double psi_rel{0.05};
  double mass_rel{0.50};
  double dry_friction_rate_N_per_s{2000.0};  // bound on |dF_f/dt|
  // formats.md: |phi_true(p) - phi(p)| <= phi_rel |phi(p)| + phi_abs_kg_per_s, per chamber.
  double phi_abs_kg_per_s{0.0};
};

// Multiplicative factors on the nominal parameters; 1 everywhere is the nominal model.
// The flow factors are constant over pressure, one admissible case of formats.md's pointwise d(p);
// so are the leakage offsets: phi_true = phi_P * phi + phi_P_offset (within phi_abs_kg_per_s).
struct Perturbation {
  double mass{1.0};
  double viscous{1.0};
  double dry_friction{1.0};
  double phi_P{1.0}, phi_N{1.0};
  double psi_P{1.0}, psi_N{1.0};
  double phi_P_offset_kg_per_s{0.0}, phi_N_offset_kg_per_s{0.0};
};

// True when every factor lies within the box scaled by `fraction` (1e-12 slack for rounding).
bool Contains(const UncertaintyBox& box, const Perturbation& p, double fraction = 1.0);

// The nominal model with its parameters multiplied by the factors of `p`.
Model Perturbed(const Model& nominal, const Perturbation& p);

}  // namespace pneumo::model
