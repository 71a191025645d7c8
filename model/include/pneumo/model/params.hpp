// The nominal model of the actuator: the numbers of a `pneumo.model/1` file (formats.md).
#pragma once

#include <span>
#include <vector>

#include <nlohmann/json.hpp>

namespace pneumo::model {

// Pressure scale of the flow polynomials' variable: coefficients are in powers of p / 1e5 Pa.
inline constexpr double kPascalPerBar = 1.0e5;

struct Geometry {
  double area_P_m2{8.0425e-4};
  double area_N_m2{4.9009e-4};
  double dead_volume_P_m3{1.0e-5};
  double dead_volume_N_m3{1.0e-5};
  double stroke_m{0.5};
};

struct Gas {
  double polytropic_k{1.2};
  double r_J_per_kg_K{287.0};
  double temperature_K{293.15};
};

// Static characteristic of one servodistributor (eq. 2): for its own input w,
// q_m(w, p) = phi(p) + psi(p, sgn w) * w. Coefficients ascend in powers of p / 1e5 Pa.
struct ChamberFlow {
  std::vector<double> phi_kg_per_s;
  std::vector<double> psi_pos_kg_per_s_V;  // filling (w > 0)
  std::vector<double> psi_neg_kg_per_s_V;  // emptying (w < 0)
};

struct Flow {
  ChamberFlow P;
  ChamberFlow N;
};

struct Mechanics {
  double mass_kg{32.0};
  double viscous_N_s_per_m{50.0};
  double dry_friction_N{20.0};     // Coulomb level while sliding
  double external_force_N{31.4};   // atmosphere on the rod, p_atm (S_P - S_N)
};

struct Model {
  Geometry geometry;
  Gas gas;
  Flow flow;
  Mechanics mechanics;
  double supply_pressure_Pa{7.0e5};
  double exhaust_pressure_Pa{1.0e5};
  // Optional blocks carried through unchanged (fit statistics, provenance).
  nlohmann::json fit;
  nlohmann::json provenance;
};

}  // namespace pneumo::model
