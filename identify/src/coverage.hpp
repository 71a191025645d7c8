// Coverage of the (u, p) plane and the box widening where it is missing (private).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dataset.hpp"
#include "equation_error.hpp"
#include "pneumo/identify/coverage.hpp"
#include "pneumo/model/box.hpp"
#include "pneumo/model/params.hpp"

namespace pneumo::identify::detail {

// A sample of a chamber's operating point: the controller's u and the chamber's pressure.
struct OperatingPoint {
  double u_V{}, p_P_Pa{}, p_N_Pa{};
};

// The nominal closed loop: `m` as the plant (exact sensors) under the twisting law of
// `controller` with `m` as its nominal model, tracking `trajectory`, one point per sample,
// after 3 s held at the start (unrecorded) for the pressures to settle.
std::vector<OperatingPoint> OperatingPoints(const model::Model& m,
                                            const model::Trajectory& trajectory,
                                            const model::ControllerSettings& controller);

// Shares of the operating points, the logs' samples and the bench points per region, the
// uncovered regions (CoverageOptions), the flags and the suggested experiment.
Coverage AssessCoverage(const model::Model& m, const std::vector<OperatingPoint>& operating,
                        const std::vector<PreparedLog>& logs, const std::vector<BenchData>& bench,
                        const CoverageOptions& options, const std::string& operating_text);

// Applied after DeriveBox: where a region is uncovered the box does not trust the fit's
// extrapolation. Near null (any chamber): phi_rel becomes max(factor x phi_rel, the default
// box's phi_rel), or with `phi_absolute` (--phi-bound absolute) phi_abs_kg_per_s becomes
// max(factor x phi_abs, the default box's phi_rel x the peak |phi| of `m` over [exhaust,
// supply]); for |u| >= 0.05 u_max, psi_rel becomes max(factor x psi_rel, the
// default box's psi_rel); relative bounds at most 0.95. Writes what it did into
// coverage->widening.
model::UncertaintyBox WidenForCoverage(const model::UncertaintyBox& box, const model::Model& m,
                                       bool phi_absolute, Coverage* coverage,
                                       const CoverageOptions& options);

// fit.coverage: the rule, the operating source, every visited region, the uncovered ones, the
// widening and the suggestion.
nlohmann::json CoverageToJson(const Coverage& coverage);

}  // namespace pneumo::identify::detail
