// A nominal model for tests, built from physics.md alone (not from pneumo's own output):
// the paper's 32/20 mm, 0.5 m cylinder, k = 1.2, T = 293 K, and the degree-5 fits of §3 for
// both chambers (the paper says the two servodistributors are the same).
#pragma once

#include "pneumo/model/params.hpp"

namespace pneumo::test {

inline model::Model PaperModel() {
  model::Model m;
  m.geometry = {8.0425e-4, 4.9009e-4, 1.0e-5, 1.0e-5, 0.5};
  m.gas = {1.2, 287.0, 293.0};
  model::ChamberFlow valve;
  valve.phi_kg_per_s = {2.24979e-4, -1.75815e-4, 9.61964e-5, -2.77780e-5, 3.75809e-6, -1.97229e-7};
  valve.psi_pos_kg_per_s_V = {1.10197e-3, -5.40270e-4, 3.85441e-4, -1.23805e-4, 1.79628e-5,
                              -9.98452e-7};
  valve.psi_neg_kg_per_s_V = {-3.97892e-4, 6.31829e-4, -2.55868e-4, 6.13814e-5, -7.09120e-6,
                              3.16411e-7};
  m.flow = {valve, valve};
  m.mechanics = {32.0, 50.0, 20.0, 31.4};
  m.supply_pressure_Pa = 7.0e5;
  m.exhaust_pressure_Pa = 1.0e5;
  return m;
}

}  // namespace pneumo::test
