// First estimate by equation error (linear least squares on smoothed derivatives) and the choice
// of the flow degree by blocked cross-validation of the simulated pressures (private).
#pragma once

#include <vector>

#include "dataset.hpp"
#include "parameters.hpp"

namespace pneumo::identify::detail {

struct BenchData {
  int chamber{};  // 0 P, 1 N
  std::vector<double> w_V, p_Pa, qm_kg_per_s;
  double sigma_kg_per_s{};
};

struct EquationErrorResult {
  int degree{};
  // Per degree 1..max: cross-validated RMS of the simulated pressures [Pa] (NaN: not tried).
  std::vector<double> cv_rms;
  double rms{};                        // final log residual RMS (normalized flow units)
  Parameters parameters;
  std::vector<double> viscous_per_log, dry_friction_per_log;  // each log alone [SI]
  bool ok{};
  std::string message;
};

// `initial` supplies the fixed dead volumes (when not free) and the scales.
EquationErrorResult FitEquationError(const std::vector<PreparedLog>& logs,
                                     const std::vector<BenchData>& bench,
                                     const model::Model& initial, double u_scale_V,
                                     const IdentifyOptions& options);

// Mass of one log by equation error with everything else fixed (held-out logs).
double EquationErrorMass(const PreparedLog& log, const model::Model& m);

}  // namespace pneumo::identify::detail
