// How fast the sliding friction the logs show can change: the data-derived
// dry_friction_rate_N_per_s of the box (private).
#pragma once

#include <vector>

#include "dataset.hpp"
#include "pneumo/model/params.hpp"

namespace pneumo::identify::detail {

using FrictionRate = IdentifyResult::FrictionRate;

// On the sliding samples of every log, the friction the identified mechanics leave over,
// sgn(v) (S_P p_P - S_N p_N - F_ext - b v - M a), binned by speed and fitted with a Stribeck
// curve F_c + dF exp(-(v / v_s)^2), dF at least the stiction the stuck intervals show
// (breakaway_N - F_c). While sliding the friction then changes at most at dF sqrt(2 / e) / v_s |a|
// (the curve's steepest slope times the acceleration), the bound used; v_s is at least the
// slowest sliding speed binned, since the data cannot tell a steeper drop below it.
// A Coulomb friction (dF ~ 0) gives a rate near 0. Too few sliding samples: `samples` 0, and the
// caller keeps the default rate.
FrictionRate DeriveFrictionRate(const model::Model& m, const std::vector<PreparedLog>& logs,
                                const std::vector<double>& masses_kg, double breakaway_N);

}  // namespace pneumo::identify::detail
