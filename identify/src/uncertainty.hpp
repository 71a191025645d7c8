// The data-derived uncertainty box (private).
#pragma once

#include <vector>

#include "dataset.hpp"
#include "equation_error.hpp"
#include "pneumo/model/box.hpp"

namespace pneumo::identify::detail {

// mass: spread of the logs' masses around the nominal plus 2 sd; viscous and dry friction: the
// larger of the logs-alone spread and 2 sd; phi, psi: 95th percentile of the flow residual
// envelope (logs' smoothed equation error with the final model, and the bench data), psi relative
// to |psi w| where |w| >= 0.2 u_max, phi where |w| < 0.05 u_max (phi crosses zero): with
// phi_absolute an absolute bound in kg/s (phi_abs_kg_per_s, phi_rel 0), per chamber from its
// bench if it has one, else from the logs; otherwise relative to the peak |phi|, as phi_rel;
// dry_friction_rate_N_per_s is left at the default here (Identify replaces it by
// DeriveFrictionRate's when the logs slide enough).
model::UncertaintyBox DeriveBox(const model::Model& m, const std::vector<PreparedLog>& logs,
                                const std::vector<BenchData>& bench,
                                const std::vector<double>& masses_kg,
                                const std::vector<double>& mass_std_kg, double viscous_std,
                                double dry_std, const EquationErrorResult& ee, double u_max_V,
                                bool phi_absolute);

// The largest |phi| of chamber `chamber` (0: P, 1: N) over 61 pressures on [exhaust, supply]:
// the scale of the relative leakage bound and the default box's worst leakage error.
double PeakAbsPhi(const model::Model& m, int chamber);

// While the carriage is stuck the friction holds the whole drive, S_P p_P - S_N p_N - F_ext
// - b v - M a, up to the breakaway force. The 99 % quantile of that force (averaged over 5 stuck
// intervals) over the Coulomb level m.mechanics.dry_friction_N, at least 1.
double BreakawayRatio(const model::Model& m, const std::vector<PreparedLog>& logs,
                      const std::vector<double>& masses_kg);

}  // namespace pneumo::identify::detail
