// The analytic segment Jacobian (forward sensitivities of the RK4 steps) against autodiff of the
// templated SegmentCost, on sliding and slow segments of a model log with several substeps.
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

TEST(IdentifySegmentJacobian, MatchesAutodiffOnSlidingAndSlowSegments) {
  const model::Model truth = test::PaperModel();
  const NamedLog named{"log", test::ModelLog(truth, 2.0, 32.0, /*ideal=*/false, 3), ""};
  IdentifyOptions options;
  const PreparedLog log = Prepare(named, truth, options);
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
    std::vector<double*> blocks{x0.data(), &P.k, P.flow[0].data(), P.flow[1].data(),
                                P.dead_volume};
    std::vector<int> sizes{seg.state_size(), 1, int(P.flow[0].size()), int(P.flow[1].size()), 2};
    if (seg.sliding()) {
      blocks.push_back(P.mechanics), sizes.push_back(2);
      blocks.push_back(P.mass.data()), sizes.push_back(1);
    }
    blocks.push_back(x1.data()), sizes.push_back(int(x1.size()));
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
    // Residuals alone (no Jacobian requested) are the same values.
    std::vector<double> rc(static_cast<std::size_t>(nr));
    ASSERT_TRUE(analytic.Evaluate(blocks.data(), rc.data(), nullptr));
    for (int i = 0; i < nr; ++i) ASSERT_EQ(rc[i], ra[i]);
    ++checked[seg.sliding() ? 1 : 0];
  }
  EXPECT_GT(checked[0], 2);
  EXPECT_GT(checked[1], 2);
}

}  // namespace
}  // namespace pneumo::identify::detail
