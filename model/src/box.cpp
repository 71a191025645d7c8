#include "pneumo/model/box.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pneumo/model/errors.hpp"

namespace pneumo::model {
namespace {

constexpr double kSlack = 1e-12;

bool WithinRelative(double factor, double rel, double fraction) {
  const double half_width = rel * fraction;
  return std::isfinite(factor) && factor >= 1.0 - half_width - kSlack &&
         factor <= 1.0 + half_width + kSlack;
}

void Scale(std::vector<double>* coefficients, double factor) {
  for (double& c : *coefficients) c *= factor;
}

bool WithinAbsolute(double offset, double bound, double fraction) {
  return std::isfinite(offset) && std::abs(offset) <= bound * fraction * (1.0 + kSlack);
}

void AddConstant(std::vector<double>* coefficients, double offset) {
  if (offset == 0.0) return;
  if (coefficients->empty()) coefficients->push_back(0.0);
  (*coefficients)[0] += offset;
}

}  // namespace

bool Contains(const UncertaintyBox& box, const Perturbation& p, double fraction) {
  PNEUMO_THROW_UNLESS(fraction >= 0.0 && std::isfinite(fraction),
                      "Contains: fraction must be >= 0");
  return WithinRelative(p.mass, box.mass_rel, fraction) &&
         WithinRelative(p.viscous, box.viscous_rel, fraction) &&
         WithinRelative(p.dry_friction, box.dry_friction_rel, fraction) &&
         WithinRelative(p.phi_P, box.phi_rel, fraction) &&
         WithinRelative(p.phi_N, box.phi_rel, fraction) &&
         WithinRelative(p.psi_P, box.psi_rel, fraction) &&
         WithinRelative(p.psi_N, box.psi_rel, fraction) &&
         WithinAbsolute(p.phi_P_offset_kg_per_s, box.phi_abs_kg_per_s, fraction) &&
         WithinAbsolute(p.phi_N_offset_kg_per_s, box.phi_abs_kg_per_s, fraction);
}

Model Perturbed(const Model& nominal, const Perturbation& p) {
  Model m = nominal;
  m.mechanics.mass_kg *= p.mass;
  m.mechanics.viscous_N_s_per_m *= p.viscous;
  m.mechanics.dry_friction_N *= p.dry_friction;
  // A constant factor on every coefficient scales the whole polynomial: phi_true = factor * phi.
  Scale(&m.flow.P.phi_kg_per_s, p.phi_P);
  Scale(&m.flow.N.phi_kg_per_s, p.phi_N);
  // Coefficient 0 is phi at p = 0: adding there shifts the whole curve by the offset.
  AddConstant(&m.flow.P.phi_kg_per_s, p.phi_P_offset_kg_per_s);
  AddConstant(&m.flow.N.phi_kg_per_s, p.phi_N_offset_kg_per_s);
  Scale(&m.flow.P.psi_pos_kg_per_s_V, p.psi_P);
  Scale(&m.flow.P.psi_neg_kg_per_s_V, p.psi_P);
  Scale(&m.flow.N.psi_pos_kg_per_s_V, p.psi_N);
  Scale(&m.flow.N.psi_neg_kg_per_s_V, p.psi_N);
  return m;
}

}  // namespace pneumo::model
