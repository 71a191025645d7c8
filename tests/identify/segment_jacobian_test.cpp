// The analytic segment Jacobian (forward sensitivities of the RK4 steps) against autodiff of the
// templated SegmentCost, on sliding and slow segments of a model log with several substeps; with
// the valves' lag fitted, its column also against central differences of the residuals.
#include <algorithm>
#include <cmath>
#include <vector>

#include <ceres/dynamic_autodiff_cost_function.h>
#include <gtest/gtest.h>

#include "identify_support.hpp"
#include "parameters.hpp"
#include "segment_jacobian.hpp"
#include "segments.hpp"
#include "simulate.hpp"
#include "support/paper_model.hpp"

namespace pneumo::identify::detail {
namespace {

// `lag_ms` < 0: no lag block; else the lag fitted, at this value [ms].
void CheckAgainstAutodiff(double lag_ms) {
  const model::Model truth = test::PaperModel();
  const NamedLog named{"log", test::ModelLog(truth, 2.0, 32.0, /*ideal=*/false, 3), ""};
  IdentifyOptions options;
  if (lag_ms >= 0.0) {
    options.estimate_valve_lag = true;
    options.valve_lag_estimate = ValveLagEstimate::kJoint;
  }
  const PreparedLog log = Prepare(named, truth, options);
  ASSERT_EQ(log.raw_u.size(), lag_ms >= 0.0 ? log.n : 0u);
  double lag = lag_ms;
  const Scaling s = MakeScaling(truth, 10.0, 4);
  Parameters P = ParametersOf(truth, s, 1);
  P.mass = {1.1};
  P.dead_volume[0] *= 1.3;  // off the truth, so that every partial is exercised
  P.mechanics[0] = 0.01, P.mechanics[1] = 0.02;
  const std::vector<unsigned char> substeps = Substeps(log, truth, 1.5e-3);
  const std::vector<Segment> segments = MakeSegments({log}, 0.15);
  const ChannelScales scale{2000.0, 1e-4, 1e-3};
  int checked[2] = {0, 0};
  for (std::size_t j = 0; j + 1 < segments.size(); ++j) {
    const Segment& seg = segments[j];
    const Segment& next = segments[seg.next];
    const int next_size = seg.sliding() && next.sliding() ? 4 : 2;
    // Start states off the measurements, huber low enough that some residuals are in its tail.
    std::vector<double> x0{log.log->p_P_Pa[seg.first] * 1.01, log.log->p_N_Pa[seg.first]};
    if (seg.sliding()) x0.push_back(log.v[seg.first]), x0.push_back(log.log->y_m[seg.first]);
    std::vector<double> x1{log.log->p_P_Pa[next.first], log.log->p_N_Pa[next.first]};
    if (next.sliding()) x1.push_back(log.v[next.first]), x1.push_back(log.log->y_m[next.first]);
    SegmentCost f{&log, &truth, &s, &scale, seg, next_size, &substeps, 1.0, 10.0, 32.0, true};
    if (lag_ms >= 0.0) f.raw_u = &log.raw_u;
    std::vector<double*> blocks{x0.data(), &P.k, P.flow[0].data(), P.flow[1].data(),
                                P.dead_volume};
    std::vector<int> sizes{seg.state_size(), 1, int(P.flow[0].size()), int(P.flow[1].size()), 2};
    if (seg.sliding()) {
      blocks.push_back(P.mechanics), sizes.push_back(2);
      blocks.push_back(P.mass.data()), sizes.push_back(1);
    }
    blocks.push_back(x1.data()), sizes.push_back(int(x1.size()));
    if (lag_ms >= 0.0) {
      blocks.push_back(&lag), sizes.push_back(1);
      ASSERT_EQ(f.lag_block(), int(blocks.size()) - 1);
    }
    SegmentJacobianCost analytic(new SegmentCost(f), sizes);  // owns its copy
    ceres::DynamicAutoDiffCostFunction<SegmentCost, 64> autodiff(
        &f, ceres::DO_NOT_TAKE_OWNERSHIP);
    for (int size : sizes) autodiff.AddParameterBlock(size);
    autodiff.SetNumResiduals(f.num_residuals());
    const int nr = f.num_residuals();
    std::vector<std::vector<double>> ja(sizes.size()), jb(sizes.size());
    std::vector<double*> pa, pb;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      ja[b].assign(std::size_t(nr * sizes[b]), 0.0), jb[b].assign(std::size_t(nr * sizes[b]), 0.0);
      pa.push_back(ja[b].data()), pb.push_back(jb[b].data());
    }
    std::vector<double> ra(static_cast<std::size_t>(nr)), rb(static_cast<std::size_t>(nr));
    ASSERT_TRUE(analytic.Evaluate(blocks.data(), ra.data(), pa.data()));
    ASSERT_TRUE(autodiff.Evaluate(blocks.data(), rb.data(), pb.data()));
    for (int i = 0; i < nr; ++i) ASSERT_NEAR(ra[i], rb[i], 1e-9 * (1.0 + std::abs(rb[i])));
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      double largest = 0.0;
      for (double v : jb[b]) largest = std::max(largest, std::abs(v));
      for (std::size_t i = 0; i < jb[b].size(); ++i)
        ASSERT_NEAR(ja[b][i], jb[b][i], 1e-9 * largest) << "segment " << j << " block " << b;
    }
    // The lag's column against central differences of the residuals (an independent method;
    // a one-sided one at the bound 0).
    if (lag_ms >= 0.0) {
      const double d = 1e-4;  // ms
      double up = lag_ms + d, down = std::max(0.0, lag_ms - d);
      std::vector<double> rp(static_cast<std::size_t>(nr)), rm(static_cast<std::size_t>(nr));
      blocks.back() = &up;
      ASSERT_TRUE(analytic.Evaluate(blocks.data(), rp.data(), nullptr));
      blocks.back() = &down;
      ASSERT_TRUE(analytic.Evaluate(blocks.data(), rm.data(), nullptr));
      blocks.back() = &lag;
      const std::vector<double>& column = ja.back();
      double largest = 0.0;
      for (double v : column) largest = std::max(largest, std::abs(v));
      ASSERT_GT(largest, 0.0) << "segment " << j;
      for (int i = 0; i < nr; ++i)
        ASSERT_NEAR(column[std::size_t(i)], (rp[i] - rm[i]) / (up - down), 2e-3 * largest)
            << "segment " << j << " residual " << i << ", lag " << lag_ms << " ms";
    }
    // Residuals alone (no Jacobian requested) are the same values.
    std::vector<double> rc(static_cast<std::size_t>(nr));
    ASSERT_TRUE(analytic.Evaluate(blocks.data(), rc.data(), nullptr));
    for (int i = 0; i < nr; ++i) ASSERT_EQ(rc[i], ra[i]);
    ++checked[seg.sliding() ? 1 : 0];
  }
  EXPECT_GT(checked[0], 2);
  EXPECT_GT(checked[1], 2);
}

TEST(IdentifySegmentJacobian, MatchesAutodiffOnSlidingAndSlowSegments) { CheckAgainstAutodiff(-1.0); }

// --valve-lag-ms fit: the lag's column (through psi, with w = -u for chamber N) at the bound 0,
// at a servovalve's 1.7 ms and at 9 ms.
TEST(IdentifySegmentJacobian, MatchesAutodiffAndFiniteDifferencesWithTheLagFitted) {
  for (const double lag_ms : {0.0, 1.7, 9.0}) CheckAgainstAutodiff(lag_ms);
}

}  // namespace
}  // namespace pneumo::identify::detail
