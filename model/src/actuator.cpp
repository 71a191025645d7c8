#include "pneumo/model/actuator.hpp"

namespace pneumo::model {

ActuatorParams<double> ParamsOf(const Model& m) {
  ActuatorParams<double> a;
  a.area_P_m2 = m.geometry.area_P_m2;
  a.area_N_m2 = m.geometry.area_N_m2;
  a.dead_volume_P_m3 = m.geometry.dead_volume_P_m3;
  a.dead_volume_N_m3 = m.geometry.dead_volume_N_m3;
  a.stroke_m = m.geometry.stroke_m;
  a.polytropic_k = m.gas.polytropic_k;
  a.r_J_per_kg_K = m.gas.r_J_per_kg_K;
  a.temperature_K = m.gas.temperature_K;
  a.flow_P = {m.flow.P.phi_kg_per_s, m.flow.P.psi_pos_kg_per_s_V, m.flow.P.psi_neg_kg_per_s_V};
  a.flow_N = {m.flow.N.phi_kg_per_s, m.flow.N.psi_pos_kg_per_s_V, m.flow.N.psi_neg_kg_per_s_V};
  a.mass_kg = m.mechanics.mass_kg;
  a.viscous_N_s_per_m = m.mechanics.viscous_N_s_per_m;
  a.external_force_N = m.mechanics.external_force_N;
  return a;
}

template StateT<double> Derivative(const ActuatorParams<double>&, const double&,
                                   const StateT<double>&, const double&);
template PaperCoefficients<double> CoefficientsOf(const ActuatorParams<double>&,
                                                  const StateT<double>&, int);

}  // namespace pneumo::model
