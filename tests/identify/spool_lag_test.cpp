// The spool lag identify puts the logs' u through (IdentifyOptions::valve_lag_s): each interval's
// u is the mean of the first-order spool position over it, checked against the analytic step
// response integrated numerically.
#include <cmath>

#include <gtest/gtest.h>

#include "dataset.hpp"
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

// The estimate's candidates end at 6 ms (then +-0.5 ms about the best): a rig whose spools lag
// 9 ms is estimated at the range's end, and the result says so; the default rig's 2 ms is not.
TEST(ValveLagEstimate, SaysWhenItIsAtTheEndOfTheCandidatesRange) {
  for (const double lag_s : {0.002, 0.009}) {
    rig::RigParams params = rig::DefaultRigParams();
    params.valve_P.spool_time_constant_s = params.valve_N.spool_time_constant_s = lag_s;
    IdentifyOptions options;
    options.estimate_valve_lag = true;
    options.coverage.enabled = false;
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

}  // namespace
}  // namespace pneumo::identify::detail
