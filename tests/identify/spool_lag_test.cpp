// The spool lag identify puts the logs' u through (IdentifyOptions::valve_lag_s): each interval's
// u is the mean of the first-order spool position over it, checked against the analytic step
// response integrated numerically.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "dataset.hpp"
#include "shooting_cost.hpp"
#include "pneumo/identify/identify.hpp"
#include "rig_support.hpp"

namespace pneumo::identify::detail {
namespace {

TEST(SpoolLog, IntervalMeansOfTheFirstOrderStepResponse) {
  const double h = 0.004, lag = 0.002;
  model::RigLog log;
  for (int k = 0; k < 12; ++k) {
    log.t_s.push_back(h * k);
    log.u_V.push_back(k < 5 ? -1.0 : 2.0);  // a step from -1 to 2 V at t_5
    for (auto* c : {&log.p_P_Pa, &log.p_N_Pa, &log.y_m, &log.v_m_s}) c->push_back(0.0);
  }
  const auto spool = SpoolLog(log, lag);
  // x(t) = 2 - 3 exp(-(t - t_5) / lag) after the step; the mean over [t_k, t_k+1] by the
  // midpoint rule on 20 000 subintervals.
  const auto mean_x = [&](int k) {
    if (k < 5) return -1.0;
    double sum = 0.0;
    const int n = 20000;
    for (int j = 0; j < n; ++j) {
      const double t = h * k + h * (j + 0.5) / n;
      sum += 2.0 - 3.0 * std::exp(-(t - 5 * h) / lag);
    }
    return sum / n;
  };
  for (int k = 0; k + 1 < 12; ++k) EXPECT_NEAR(spool->u_V[k], mean_x(k), 1e-9) << "interval " << k;
  EXPECT_EQ(spool->u_V[11], 2.0);  // the last sample keeps its u
  EXPECT_EQ(spool->t_s, log.t_s);
  // Hand values: the step's first interval averages 2 - 3 (lag / h) (1 - e^-2) = 0.70300 V.
  EXPECT_NEAR(spool->u_V[5], 2.0 - 1.5 * (1.0 - std::exp(-2.0)), 1e-12);
}

// The default rig with spools of this lag, and the options that estimate it (`how`), coverage off.
rig::RigParams RigWithSpoolLag(double lag_s) {
  rig::RigParams params = rig::DefaultRigParams();
  params.valve_P.spool_time_constant_s = params.valve_N.spool_time_constant_s = lag_s;
  return params;
}
IdentifyOptions EstimatingTheLag(ValveLagEstimate how) {
  IdentifyOptions options;
  options.estimate_valve_lag = true;
  options.valve_lag_estimate = how;
  options.coverage.enabled = false;
  return options;
}

// The estimate's candidates end at 6 ms (then +-0.5 ms about the best): a rig whose spools lag
// 9 ms is estimated at the range's end, and the result says so; the default rig's 2 ms is not.
TEST(ValveLagEstimate, SaysWhenItIsAtTheEndOfTheCandidatesRange) {
  for (const double lag_s : {0.002, 0.009}) {
    const rig::RigParams params = RigWithSpoolLag(lag_s);
    const IdentifyOptions options = EstimatingTheLag(ValveLagEstimate::kScan);
    const IdentifyResult r = Identify({test::RigTrackingLog(params, 27.0, 1.0, 12.0, 5)},
                                      test::PerturbedInitial(params), test::RigFlowBench(params), options);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_TRUE(r.valve_lag_estimated);
    EXPECT_GE(r.valve_lag_scores.size(), 8u);  // 0..6 ms and at least one neighbour
    EXPECT_EQ(r.valve_lag_at_range_end, lag_s > 0.006) << "estimate " << r.valve_lag_s << " s";
    if (lag_s < 0.006) {
      EXPECT_NEAR(r.valve_lag_s, lag_s, 0.001);
    }
  }
}

// The fitted lag's input (SpoolInput, inside the residuals) is SpoolLog's interval means, from a
// warm-up of 16 lags instead of the log's start, and its jet slope in the lag is the finite
// difference of SpoolLog's; at lag 0 the means are u and the slope the formula's limit.
TEST(SpoolInput, IsTheSpoolLogsMeansWithTheirSlopeInTheLag) {
  const double h = 0.004;
  model::RigLog log;
  for (int k = 0; k < 60; ++k) {
    log.t_s.push_back(h * k);
    log.u_V.push_back(std::sin(0.7 * k) + (k % 7 < 3 ? 1.5 : -2.0));  // steps of a few volts
    for (auto* c : {&log.p_P_Pa, &log.p_N_Pa, &log.y_m, &log.v_m_s}) c->push_back(0.0);
  }
  using Jet = ceres::Jet<double, 1>;
  for (const double lag : {0.002, 0.009}) {
    const double d = 1e-7;
    const auto at = SpoolLog(log, lag), above = SpoolLog(log, lag + d), below = SpoolLog(log, lag - d);
    const int first = 40;
    SpoolInput<Jet> input(log.t_s, log.u_V, first, Jet(lag, 0));
    for (int i = first; i < 58; ++i) {
      const Jet mean = input.Next(i);
      EXPECT_NEAR(mean.a, at->u_V[i], 1e-6) << "lag " << lag << ", interval " << i;
      const double slope = (above->u_V[i] - below->u_V[i]) / (2 * d);
      EXPECT_NEAR(mean.v[0], slope, 1e-4 * std::max(1.0, std::abs(slope))) << "lag " << lag << ", interval " << i;
    }
  }
  SpoolInput<Jet> input(log.t_s, log.u_V, 10, Jet(0.0, 0));
  for (int i = 10; i < 20; ++i) {
    const Jet mean = input.Next(i);
    EXPECT_EQ(mean.a, log.u_V[i]);
    EXPECT_NEAR(mean.v[0], (log.u_V[i - 1] - log.u_V[i]) / h, 1e-12);
  }
}

// --valve-lag-ms fit: the lag is one parameter more of the output-error fit. On the virtual rig
// it lands on the spools' own lag, 2 ms and 9 ms (beyond the scan's candidates), with a standard
// deviation, and the analytic segment Jacobians agree with autodiff's.
TEST(ValveLagFit, EstimatesTheRigsLagWithTheModel) {
  for (const double lag_s : {0.002, 0.009}) {
    const rig::RigParams params = RigWithSpoolLag(lag_s);
    IdentifyOptions options = EstimatingTheLag(ValveLagEstimate::kJoint);
    const std::vector<NamedLog> logs = {test::RigTrackingLog(params, 27.0, 1.0, 12.0, 5)};
    const IdentifyResult r = Identify(logs, test::PerturbedInitial(params), test::RigFlowBench(params), options);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_TRUE(r.valve_lag_estimated);
    EXPECT_TRUE(r.valve_lag_scores.empty());
    EXPECT_FALSE(r.valve_lag_at_range_end);
    EXPECT_NEAR(r.valve_lag_s, lag_s, 0.5e-3);
    const auto p = std::find_if(r.parameters.begin(), r.parameters.end(),
                                [](const ParameterEstimate& e) { return e.name == "valve_lag_ms"; });
    ASSERT_NE(p, r.parameters.end());
    EXPECT_NEAR(p->value, 1e3 * r.valve_lag_s, 1e-12);
    EXPECT_GT(p->std_dev, 0.0);
    EXPECT_LT(p->std_dev, 0.5);  // ms
    const nlohmann::json& lag_json = r.model.fit.at("valve_lag");
    EXPECT_EQ(lag_json.at("lag_s").get<double>(), r.valve_lag_s);
    EXPECT_EQ(lag_json.at("sd_s").get<double>(), 1e-3 * p->std_dev);
    EXPECT_FALSE(lag_json.at("at_range_end").get<bool>());
    EXPECT_EQ(r.model.provenance.at("options").at("valve_lag_estimate"), "joint");
    EXPECT_EQ(r.model.provenance.at("options").at("valve_lag_start_s").get<double>(), 0.002);
    EXPECT_EQ(r.model.provenance.at("options").at("valve_lag_s").get<double>(), 0.0);  // as asked
    // The first pass at flow degree 2, where the degree was then chosen: near the rig's lag too.
    ASSERT_TRUE(std::isfinite(r.valve_lag_first_pass_s));
    EXPECT_NEAR(r.valve_lag_first_pass_s, lag_s, 0.5e-3);
    EXPECT_EQ(lag_json.at("first_pass_s").get<double>(), r.valve_lag_first_pass_s);
    EXPECT_EQ(r.model.provenance.at("options").at("valve_lag_first_pass_degree").get<int>(), 2);
    EXPECT_EQ(r.model.provenance.at("options").at("valve_lag_first_pass_s").get<double>(),
              r.valve_lag_first_pass_s);
    std::printf("rig lag %.1f ms: fitted %.3f ms, sd %.2g ms (first pass %.3f ms)\n", 1e3 * lag_s,
                p->value, p->std_dev, 1e3 * r.valve_lag_first_pass_s);
    if (lag_s == 0.002) {
      options.autodiff_segments = true;
      const IdentifyResult a = Identify(logs, test::PerturbedInitial(params), test::RigFlowBench(params), options);
      ASSERT_TRUE(a.ok()) << a.message;
      EXPECT_NEAR(a.valve_lag_s / r.valve_lag_s, 1.0, 1e-6);
      EXPECT_NEAR(a.model.gas.polytropic_k / r.model.gas.polytropic_k, 1.0, 1e-6);
      const auto q = std::find_if(a.parameters.begin(), a.parameters.end(),
                                  [](const ParameterEstimate& e) { return e.name == "valve_lag_ms"; });
      ASSERT_NE(q, a.parameters.end());
      EXPECT_NEAR(q->std_dev / p->std_dev, 1.0, 1e-3);  // the lag's column scales its sd
    }
  }
}

// A first pass that does not converge gives no start: the final fit starts at the default 2 ms,
// and the model says why (here both stop at two iterations: the record is what is tested).
TEST(ValveLagFit, AFirstPassThatGivesNoLagIsRecorded) {
  const rig::RigParams params = RigWithSpoolLag(0.002);
  IdentifyOptions options = EstimatingTheLag(ValveLagEstimate::kJoint);
  options.max_iterations = 2;
  const std::vector<NamedLog> logs = {test::RigTrackingLog(params, 27.0, 1.0, 12.0, 5)};
  const IdentifyResult r = Identify(logs, test::PerturbedInitial(params), test::RigFlowBench(params), options);
  EXPECT_EQ(r.status, IdentifyStatus::kNotConverged) << r.message;
  EXPECT_FALSE(std::isfinite(r.valve_lag_first_pass_s));
  EXPECT_NE(r.valve_lag_first_pass_note.find("gave no lag (not_converged"), std::string::npos)
      << r.valve_lag_first_pass_note;
  EXPECT_NE(r.valve_lag_first_pass_note.find("started at 2 ms"), std::string::npos) << r.valve_lag_first_pass_note;
  EXPECT_EQ(r.model.fit.at("valve_lag").at("first_pass_note").get<std::string>(), r.valve_lag_first_pass_note);
  EXPECT_FALSE(r.model.fit.at("valve_lag").contains("first_pass_s"));
}

}  // namespace
}  // namespace pneumo::identify::detail
