// On data simulated by the model itself (ModelPlant: sticking Coulomb friction, ideal sensors,
// PRBS-rich closed loop), identification recovers the parameters to 4 significant digits.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identify_support.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/model/actuator.hpp"
#include "support/paper_model.hpp"

namespace pneumo::identify {
namespace {

// Largest |q_fit - q_true| over the pressures p in [lo, hi] and w in {-10, -5, 0, 5, 10} V,
// relative to the largest |q_true| there. [lo, hi] is what the logs visit: outside it the data
// say nothing about the polynomials.
double FlowError(const model::ChamberFlow& fit, const model::ChamberFlow& truth, double lo,
                 double hi) {
  const model::FlowPolynomialsT<double> f{fit.phi_kg_per_s, fit.psi_pos_kg_per_s_V,
                                          fit.psi_neg_kg_per_s_V};
  const model::FlowPolynomialsT<double> t{truth.phi_kg_per_s, truth.psi_pos_kg_per_s_V,
                                          truth.psi_neg_kg_per_s_V};
  double err = 0.0, scale = 0.0;
  for (double w : {-10.0, -5.0, 0.0, 5.0, 10.0})
    for (int i = 0; i <= 40; ++i) {
      const double p = lo + (hi - lo) * i / 40.0;
      err = std::max(err, std::abs(model::MassFlow(f, w, p) - model::MassFlow(t, w, p)));
      scale = std::max(scale, std::abs(model::MassFlow(t, w, p)));
    }
  return err / scale;
}

std::pair<double, double> Visited(const std::vector<NamedLog>& logs, bool chamber_P) {
  double lo = 1e300, hi = -1e300;
  for (const auto& l : logs)
    for (double p : chamber_P ? l.log.p_P_Pa : l.log.p_N_Pa) lo = std::min(lo, p), hi = std::max(hi, p);
  return {lo, hi};
}

// Measured (flow degree 5 forced, 0.3 s solve in Release, 18 iterations): k, masses, b and F_dry
// within 1e-7 relative, flow error over the visited pressures 2e-7 (P) / 1.3e-6 (N) of max |q|,
// p_P fit 100.000 %, y 0.2 s ahead 99.995 % / 99.94 %. (At 0.1-0.7 % before: the plant froze for
// a whole sample when a breakaway stopped within its step, and the slow intervals' y, v were
// interpolated linearly; with linear v, b and F_dry are still 1.5e-4 off.)
TEST(IdentifyModelData, RecoversParametersToFourSignificantDigits) {
  model::Model truth = test::PaperModel();
  truth.gas.polytropic_k = 1.27;
  truth.mechanics = {30.0, 65.0, 24.0, 31.4};
  // The two logs differ in mass; their priors are 30 % off.
  model::Model heavy = truth;
  heavy.mechanics.mass_kg = 45.0;
  const std::vector<NamedLog> logs = {
      {"light", test::ModelLog(truth, 4.0, 30.0 * 1.3, /*ideal=*/true, 1), ""},
      {"heavy", test::ModelLog(heavy, 4.0, 45.0 * 0.7, /*ideal=*/true, 2), ""}};
  model::Model initial = test::PaperModel();  // k 1.2, 32 kg, b 50, F 20
  IdentifyOptions options;
  options.flow_degree = 5;           // the truth's degree
  options.integration_step_s = 1e-3;  // the plant's RK4 step: the same discretization
  const IdentifyResult r = Identify(logs, initial, {}, options);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& m = r.model;
  EXPECT_NEAR(m.gas.polytropic_k / 1.27, 1.0, 5e-5);
  EXPECT_NEAR(r.logs[0].mass_kg / 30.0, 1.0, 5e-5);
  EXPECT_NEAR(r.logs[1].mass_kg / 45.0, 1.0, 5e-5);
  EXPECT_NEAR(m.mechanics.viscous_N_s_per_m / 65.0, 1.0, 5e-5);
  EXPECT_NEAR(m.mechanics.dry_friction_N / 24.0, 1.0, 5e-5);
  const auto [pP_lo, pP_hi] = Visited(logs, /*chamber_P=*/true);
  const auto [pN_lo, pN_hi] = Visited(logs, /*chamber_P=*/false);
  EXPECT_LT(FlowError(m.flow.P, truth.flow.P, pP_lo, pP_hi), 1e-4);
  EXPECT_LT(FlowError(m.flow.N, truth.flow.N, pN_lo, pN_hi), 1e-4);
  EXPECT_GT(r.logs[0].p_P_fit_percent, 99.9);
  EXPECT_GT(r.logs[0].position_fit_percent, 99.9);
}

// The autodiff through eq. 1-4 stays available (--autodiff) and is the reference of the
// analytic sensitivities the fit uses by default: both land on the same parameters.
TEST(IdentifyModelData, AutodiffAndAnalyticSegmentJacobiansGiveTheSameFit) {
  model::Model truth = test::PaperModel();
  truth.mechanics = {30.0, 65.0, 24.0, 31.4};
  const std::vector<NamedLog> logs = {{"light", test::ModelLog(truth, 2.0, 30.0 * 1.3, true, 1), ""}};
  IdentifyOptions options;
  options.flow_degree = 3;
  options.compute_covariance = false;
  const IdentifyResult analytic = Identify(logs, test::PaperModel(), {}, options);
  options.autodiff_segments = true;
  const IdentifyResult autodiff = Identify(logs, test::PaperModel(), {}, options);
  ASSERT_TRUE(analytic.ok()) << analytic.message;
  ASSERT_TRUE(autodiff.ok()) << autodiff.message;
  EXPECT_NEAR(autodiff.model.gas.polytropic_k / analytic.model.gas.polytropic_k, 1.0, 1e-6);
  EXPECT_NEAR(autodiff.logs[0].mass_kg / analytic.logs[0].mass_kg, 1.0, 1e-6);
  EXPECT_NEAR(autodiff.model.mechanics.viscous_N_s_per_m / analytic.model.mechanics.viscous_N_s_per_m,
              1.0, 1e-6);
  EXPECT_NEAR(autodiff.model.mechanics.dry_friction_N / analytic.model.mechanics.dry_friction_N, 1.0,
              1e-6);
}

// ceres::Covariance and the inverted reduced information are the same covariance: the standard
// deviations agree on a noisy log.
TEST(IdentifyModelData, CeresCovarianceAndTheReducedInformationAgree) {
  model::Model truth = test::PaperModel();
  const std::vector<NamedLog> logs = {{"noisy", test::ModelLog(truth, 2.0, 32.0, false, 3), ""}};
  IdentifyOptions options;
  options.flow_degree = 3;
  options.ceres_covariance = true;
  const IdentifyResult ceres_cov = Identify(logs, test::PaperModel(), {}, options);
  options.ceres_covariance = false;
  const IdentifyResult reduced = Identify(logs, test::PaperModel(), {}, options);
  ASSERT_TRUE(ceres_cov.ok()) << ceres_cov.message;
  ASSERT_TRUE(reduced.ok()) << reduced.message;
  ASSERT_EQ(ceres_cov.parameters.size(), reduced.parameters.size());
  for (std::size_t i = 0; i < reduced.parameters.size(); ++i) {
    ASSERT_TRUE(std::isfinite(ceres_cov.parameters[i].std_dev)) << ceres_cov.parameters[i].name;
    EXPECT_NEAR(reduced.parameters[i].std_dev / ceres_cov.parameters[i].std_dev, 1.0, 1e-6)
        << reduced.parameters[i].name;
  }
}

}  // namespace
}  // namespace pneumo::identify
