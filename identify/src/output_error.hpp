// The output-error refinement in Ceres: multiple shooting with eq. 1-4 integrated by RK4 inside
// the residuals (private).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dataset.hpp"
#include "equation_error.hpp"
#include "parameters.hpp"
#include "pneumo/identify/identify.hpp"

namespace pneumo::identify::detail {

constexpr double kLargestValveLagMs = 1e3 * kLargestValveLagS;

struct SolveReport {
  bool converged{};
  std::string message;
  int iterations{};
  double initial_cost{}, final_cost{};
  double time_s{};
  std::size_t residuals{}, parameters{};
};

// In the normalized units of Parameters, shared parameters in ParameterNames order.
struct Statistics {
  bool covariance_ok{};
  std::string message;
  std::vector<double> std_dev;  // scaled by the residual variance factor
  Eigen::MatrixXd correlation;
  double condition_number{};
  double variance_factor{};
  std::vector<std::pair<double, Eigen::VectorXd>> weak;  // relative eigenvalue, direction
};

class OutputErrorFit {
 public:
  OutputErrorFit(const std::vector<PreparedLog>& logs, const std::vector<BenchData>& bench,
                 const model::Model& initial, const Scaling& scaling, const Parameters& start,
                 const IdentifyOptions& options);
  ~OutputErrorFit();
  OutputErrorFit(const OutputErrorFit&) = delete;
  OutputErrorFit& operator=(const OutputErrorFit&) = delete;

  // Solves, re-estimates each log's channel scales from the residuals (robustly; only upward,
  // so that model mismatch rather than sensor noise sets the weights), and solves again when
  // they changed.
  SolveReport Solve();
  const Parameters& parameters() const;
  // With `with_covariance` false, only the condition number and the weak directions (no inverse).
  Statistics ComputeStatistics(bool with_covariance = true) const;
  std::size_t segment_count() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pneumo::identify::detail
