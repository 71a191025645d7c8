#include "pneumo/rig/iso_valve.hpp"

#include <algorithm>
#include <cmath>

namespace pneumo::rig {

double IsoFlowFunction(double pressure_ratio, double critical_ratio, double laminar_ratio) {
  const auto subsonic = [critical_ratio](double r) {
    const double z = (r - critical_ratio) / (1.0 - critical_ratio);
    return std::sqrt(std::max(0.0, 1.0 - z * z));
  };
  if (pressure_ratio <= critical_ratio) return 1.0;
  if (pressure_ratio <= laminar_ratio) return subsonic(pressure_ratio);
  if (pressure_ratio >= 1.0) return 0.0;
  // Linear in the pressure drop, matching the subsonic branch at laminar_ratio.
  return subsonic(laminar_ratio) * (1.0 - pressure_ratio) / (1.0 - laminar_ratio);
}

double RestrictionMassFlow(const ValveParams& valve,
                           double conductance_m3_per_s_Pa,
                           double p_A_Pa,
                           double p_B_Pa,
                           double temperature_K) {
  const bool forward = p_A_Pa >= p_B_Pa;
  const double p_up = forward ? p_A_Pa : p_B_Pa;
  const double p_down = forward ? p_B_Pa : p_A_Pa;
  if (p_up <= 0.0) return 0.0;
  const double g = conductance_m3_per_s_Pa * valve.reference_density_kg_m3 * p_up *
                   std::sqrt(valve.reference_temperature_K / temperature_K) *
                   IsoFlowFunction(p_down / p_up, valve.critical_ratio, valve.laminar_ratio);
  return forward ? g : -g;
}

double ValveMassFlow(const ValveParams& valve,
                     double spool_V,
                     double p_Pa,
                     double supply_pressure_Pa,
                     double exhaust_pressure_Pa,
                     double temperature_K) {
  const double opening = std::clamp(spool_V / valve.u_max_V, -1.0, 1.0);
  const double c_max = valve.sonic_conductance_max_m3_per_s_Pa;
  const double c_leak = valve.leakage_fraction * c_max;
  const double c_supply = c_max * std::max(opening, 0.0) + c_leak;
  const double c_exhaust = c_max * std::max(-opening, 0.0) + c_leak;
  return RestrictionMassFlow(valve, c_supply, supply_pressure_Pa, p_Pa, temperature_K) -
         RestrictionMassFlow(valve, c_exhaust, p_Pa, exhaust_pressure_Pa, temperature_K) +
         valve.flow_offset_kg_per_s;
}

const ValveParams& ValveOf(const RigParams& params, Chamber chamber) {
  return chamber == Chamber::kP ? params.valve_P : params.valve_N;
}

double ChamberMassFlow(const RigParams& params, Chamber chamber, double spool_V, double p_Pa) {
  return ValveMassFlow(ValveOf(params, chamber),
                       spool_V,
                       p_Pa,
                       params.supply_pressure_Pa,
                       params.exhaust_pressure_Pa,
                       params.gas.temperature_K);
}

}  // namespace pneumo::rig
