// Parameter statistics of the output-error fit: the Schur-reduced information of the shared
// parameters (segment states eliminated) for the condition number and the poorly identifiable
// directions; the covariance from ceres::Covariance or, the same matrix, that information inverted.
#include <cmath>
#include <limits>

#include <Eigen/Sparse>

#include "output_error_impl.hpp"

namespace pneumo::identify::detail {
namespace {

// Directions with a relative eigenvalue below this carry (numerically) no information.
constexpr double kWeakEigenvalue = 1e-10;

}  // namespace

Statistics OutputErrorFit::ComputeStatistics(bool with_covariance) const {
  Impl& im = *impl_;
  Statistics st;
  const std::vector<double*> shared = im.SharedBlocks();
  const std::vector<int> sizes = im.SharedSizes();
  int ng = 0;
  for (int s : sizes) ng += s;

  // Reduced information S = H_gg - H_gs H_ss^-1 H_sg from the Jacobian at the solution.
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = shared;
  for (auto& x : im.states) eo.parameter_blocks.push_back(x.data());
  eo.num_threads = std::max(1, im.options.num_threads);
  double cost = 0.0;
  ceres::CRSMatrix crs;
  im.problem.Evaluate(eo, &cost, nullptr, nullptr, &crs);
  // The shared columns are dense (every segment touches them), the states' sparse: a dense
  // J_g^T J_g and sparse products for the rest avoid a sparse product over the dense part.
  const int ns = crs.num_cols - ng;
  Eigen::MatrixXd Jg = Eigen::MatrixXd::Zero(crs.num_rows, ng);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(crs.values.size());
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      if (crs.cols[k] < ng)
        Jg(r, crs.cols[k]) = crs.values[k];
      else
        triplets.emplace_back(r, crs.cols[k] - ng, crs.values[k]);
    }
  bool reduced = true;
  Eigen::MatrixXd S = Jg.transpose() * Jg;
  if (ns > 0) {
    Eigen::SparseMatrix<double> Js(crs.num_rows, ns);
    Js.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::SparseMatrix<double> Hss = (Js.transpose() * Js).pruned();
    const Eigen::MatrixXd Hsg = Js.transpose() * Jg;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Hss);
    reduced = ldlt.info() == Eigen::Success;
    if (reduced) S -= Hsg.transpose() * ldlt.solve(Hsg);
  }
  const int m = crs.num_rows;
  const int n_total = crs.num_cols;
  st.variance_factor = m > n_total ? 2.0 * cost / double(m - n_total) : 1.0;

  Eigen::VectorXd d = S.diagonal().cwiseMax(0.0).cwiseSqrt();
  Eigen::VectorXd inv_d(ng);
  for (int i = 0; i < ng; ++i) inv_d(i) = d(i) > 0.0 ? 1.0 / d(i) : 0.0;
  const Eigen::MatrixXd Sn = inv_d.asDiagonal() * S * inv_d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Sn);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double lmax = std::max(lambda.maxCoeff(), std::numeric_limits<double>::min());
  st.condition_number = lambda.minCoeff() > 0.0 ? lmax / lambda.minCoeff()
                                                : std::numeric_limits<double>::infinity();
  for (int i = 0; i < ng; ++i) {
    if (d(i) == 0.0) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(ng);
      e(i) = 1.0;
      st.weak.emplace_back(0.0, e);
    }
  }
  for (int i = 0; i < ng; ++i)
    if (lambda(i) / lmax < kWeakEigenvalue) st.weak.emplace_back(lambda(i) / lmax, eig.eigenvectors().col(i));

  st.std_dev.assign(ng, std::nan(""));
  st.correlation = Eigen::MatrixXd::Constant(ng, ng, std::nan(""));
  if (!im.options.compute_covariance || !with_covariance) {
    st.message = "covariance not computed (option)";
    return st;
  }
  if (!st.weak.empty() || !reduced) {
    st.message = "the problem is rank deficient: the information of the shared parameters "
                 "could not be inverted";
    return st;
  }
  // The covariance of the shared parameters with the segment states marginalized: by
  // ceres::Covariance (sparse QR of the whole Jacobian), or as the inverse of the reduced
  // information from the eigen-analysis above, the same matrix at a fraction of the cost.
  Eigen::MatrixXd C(ng, ng);
  if (im.options.ceres_covariance) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    co.num_threads = std::max(1, im.options.num_threads);
    ceres::Covariance covariance(co);
    const std::vector<const double*> cshared(shared.begin(), shared.end());
    if (!covariance.Compute(cshared, &im.problem) ||
        !covariance.GetCovarianceMatrix(cshared, C.data())) {
      st.message = "the problem is rank deficient: ceres::Covariance could not invert the "
                   "information of the shared parameters";
      return st;
    }
  } else {
    const Eigen::MatrixXd Vs = inv_d.asDiagonal() * eig.eigenvectors();
    C = Vs * lambda.cwiseInverse().asDiagonal() * Vs.transpose();
  }
  C = 0.5 * (C + C.transpose()).eval();  // column- vs row-major makes no difference: symmetric
  C *= st.variance_factor;
  for (int i = 0; i < ng; ++i) st.std_dev[i] = std::sqrt(std::max(C(i, i), 0.0));
  for (int i = 0; i < ng; ++i)
    for (int j = 0; j < ng; ++j)
      st.correlation(i, j) = C(i, j) / std::max(st.std_dev[i] * st.std_dev[j], 1e-300);
  st.covariance_ok = true;
  return st;
}

}  // namespace pneumo::identify::detail
