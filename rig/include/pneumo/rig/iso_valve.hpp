// ISO 6358 flow of the rig's three-way servodistributors (physics.md §3, the MathWorks
// "Pneumatic orifice (ISO 6358)" form):
//
//   G = C rho_0 p_up sqrt(T_0 / T_up) f(p_down / p_up)
//   f(r) = 1                                        r <= b        (choked)
//   f(r) = sqrt(1 - ((r - b) / (1 - b))^2)          b < r <= r_l  (subsonic)
//   f(r) = f(r_l) (1 - r) / (1 - r_l)               r_l < r <= 1  (laminar, linear, f(1) = 0)
//
// A three-way valve with spool x (in V, |x| <= u_max) connects the chamber to the supply through
// C_s = C_max max(x, 0) / u_max + C_leak and to the exhaust through
// C_e = C_max max(-x, 0) / u_max + C_leak, C_leak = leakage_fraction C_max.
#pragma once

#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig {

// f(r) above for a pressure ratio r = p_down / p_up in [0, 1] (r < 0 counts as choked, r >= 1
// gives 0).
double IsoFlowFunction(double pressure_ratio, double critical_ratio, double laminar_ratio);

// Signed mass flow from port A to port B through a restriction of sonic conductance C: positive
// when p_A > p_B, with the ISO law applied in whichever direction the pressure drop points.
double RestrictionMassFlow(const ValveParams& valve,
                           double conductance_m3_per_s_Pa,
                           double p_A_Pa,
                           double p_B_Pa,
                           double temperature_K);

// Mass flow into a chamber at p_Pa (kg/s, positive fills) for spool position spool_V.
double ValveMassFlow(const ValveParams& valve,
                     double spool_V,
                     double p_Pa,
                     double supply_pressure_Pa,
                     double exhaust_pressure_Pa,
                     double temperature_K);

// The same for one of the rig's chambers, with the rig's supply, exhaust and temperature.
enum class Chamber { kP, kN };
const ValveParams& ValveOf(const RigParams& params, Chamber chamber);
double ChamberMassFlow(const RigParams& params, Chamber chamber, double spool_V, double p_Pa);

}  // namespace pneumo::rig
