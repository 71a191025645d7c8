#include "parameters.hpp"

#include <algorithm>

namespace pneumo::identify::detail {

Parameters ParametersOf(const model::Model& m, const Scaling& s, std::size_t logs) {
  Parameters p;
  p.k = std::clamp(m.gas.polytropic_k, 1.0, 1.4);
  p.flow[0] = FromBar(s, m.flow.P);
  p.flow[1] = FromBar(s, m.flow.N);
  p.dead_volume[0] = m.geometry.dead_volume_P_m3 / (m.geometry.area_P_m2 * m.geometry.stroke_m);
  p.dead_volume[1] = m.geometry.dead_volume_N_m3 / (m.geometry.area_N_m2 * m.geometry.stroke_m);
  p.mechanics[0] = m.mechanics.viscous_N_s_per_m * s.velocity_scale_m_s / s.force_scale_N;
  p.mechanics[1] = m.mechanics.dry_friction_N / s.force_scale_N;
  p.mass.assign(logs, 1.0);
  return p;
}

double ViscousOf(const Scaling& s, const Parameters& p) {
  return p.mechanics[0] * s.force_scale_N / s.velocity_scale_m_s;
}
double DryFrictionOf(const Scaling& s, const Parameters& p) {
  return p.mechanics[1] * s.force_scale_N;
}

model::Model ModelOf(const model::Model& initial, const Scaling& s, const Parameters& p,
                     const std::vector<double>& mass_prior_kg) {
  model::Model m = initial;
  m.gas.polytropic_k = p.k;
  m.flow.P = ToBar(s, p.flow[0].data());
  m.flow.N = ToBar(s, p.flow[1].data());
  m.geometry.dead_volume_P_m3 = p.dead_volume[0] * m.geometry.area_P_m2 * m.geometry.stroke_m;
  m.geometry.dead_volume_N_m3 = p.dead_volume[1] * m.geometry.area_N_m2 * m.geometry.stroke_m;
  m.mechanics.viscous_N_s_per_m = ViscousOf(s, p);
  m.mechanics.dry_friction_N = DryFrictionOf(s, p);
  if (!p.mass.empty()) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t l = 0; l < p.mass.size(); ++l) {
      lo = std::min(lo, p.mass[l] * mass_prior_kg[l]);
      hi = std::max(hi, p.mass[l] * mass_prior_kg[l]);
    }
    m.mechanics.mass_kg = 0.5 * (lo + hi);
  }
  m.fit = nlohmann::json::object();
  m.provenance = nlohmann::json::object();
  return m;
}

std::vector<std::string> ParameterNames(int degree, bool dead_volumes, bool valve_lag,
                                        const std::vector<std::string>& log_names) {
  std::vector<std::string> names{"polytropic_k"};
  const char* parts[3] = {"phi", "psi_pos", "psi_neg"};
  for (const char* chamber : {"P", "N"})
    for (const char* part : parts)
      for (int j = 0; j <= degree; ++j)
        names.push_back(std::string(part) + "_" + chamber + "_z" + std::to_string(j));
  if (dead_volumes) {
    names.push_back("dead_volume_P_m3");
    names.push_back("dead_volume_N_m3");
  }
  if (valve_lag) names.push_back("valve_lag_ms");
  names.push_back("viscous_N_s_per_m");
  names.push_back("dry_friction_N");
  for (const auto& log : log_names) names.push_back("mass_kg[" + log + "]");
  return names;
}

}  // namespace pneumo::identify::detail
