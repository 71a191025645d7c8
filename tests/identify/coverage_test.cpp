// What the data cannot tell, on the virtual rig: logs that never visit small |u| leave the
// near-null flow of the unbenched chamber uncovered, although the operating trajectory rests
// there during its holds; identify says so, widens phi by its stated rule, and suggests the
// `holds` experiment, which run through the library (as `pneumo-rig record` does) covers it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "coverage.hpp"
#include "pneumo/identify/identify.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::identify {
namespace {

constexpr double kMassKg = 17.0;

std::size_t NearNullSamples(const model::RigLog& log, double limit_V) {
  std::size_t n = 0;
  for (double u : log.u_V) n += std::abs(u) < limit_V;
  return n;
}

// The peak |phi| of one chamber's fitted leakage over [exhaust, supply] (61 points), by Horner in
// p / 1 bar: computed here, not by identify.
double PeakLeakage(const model::Model& m, const std::vector<double>& phi) {
  double peak = 0.0;
  for (int i = 0; i <= 60; ++i) {
    const double p = m.exhaust_pressure_Pa + (m.supply_pressure_Pa - m.exhaust_pressure_Pa) * i / 60.0;
    double value = 0.0;
    for (auto c = phi.rbegin(); c != phi.rend(); ++c) value = value * (p / 1e5) + *c;
    peak = std::max(peak, std::abs(value));
  }
  return peak;
}

bool NearNullFinding(const Coverage& c, int chamber) {
  for (const CoverageFinding& f : c.uncovered)
    if (f.chamber == chamber && f.input == InputBin::kNearNull) return true;
  return false;
}

// The widening follows the chosen bound, not the box's value: a relative phi bound of 0 (no
// evidence) widens to the default box's 0.15 and claims no absolute part; the absolute one
// widens phi_abs_kg_per_s to 0.15 x the peak |phi| (here phi = 1e-4 - 2e-5 p/bar on [1, 7] bar:
// 8e-5 kg/s at 1 bar, -4e-5 at 7 bar, so the peak |phi| is 8e-5).
TEST(Coverage, WideningFollowsTheChosenBound) {
  model::Model m;
  m.exhaust_pressure_Pa = 1e5;
  m.supply_pressure_Pa = 7e5;
  m.flow.P.phi_kg_per_s = m.flow.N.phi_kg_per_s = {1e-4, -2e-5};
  model::UncertaintyBox box;
  box.phi_rel = 0.0;
  box.phi_abs_kg_per_s = 0.0;
  for (const bool absolute : {false, true}) {
    Coverage c;
    c.uncovered_near_null[1] = true;
    const model::UncertaintyBox out = detail::WidenForCoverage(box, m, absolute, &c, CoverageOptions{});
    if (absolute) {
      EXPECT_EQ(out.phi_rel, 0.0);
      EXPECT_NEAR(out.phi_abs_kg_per_s, 0.15 * 8e-5, 1e-18);
    } else {
      EXPECT_EQ(out.phi_rel, 0.15);
      EXPECT_EQ(out.phi_abs_kg_per_s, 0.0);
    }
    EXPECT_FALSE(c.widening.empty());
  }
}

TEST(Coverage, NearNullUncoveredByLargeDitherIsReportedWidenedAndCoveredByHolds) {
  rig::RigParams params = rig::DefaultRigParams();
  params.mass_kg = kMassKg;
  // u = kp (y_ref - y) - kd v + d with d = +-4 V: while |y_ref - y| < 0.2 m and |v| < 0.6 m/s
  // the loop's part is under 10 * 0.2 + 2 * 0.6 = 3.2 V, so |u| >= 0.8 V: no near-null sample.
  rig::TrackingExperimentOptions large;
  large.duration_s = 15.0;
  large.prbs_amplitude_V = 4.0;
  large.kp_V_per_m = 10.0;
  large.kd_V_s_per_m = 2.0;
  large.seed = 3;
  const std::vector<NamedLog> logs{{"large_prbs", rig::RecordTrackingExperiment(params, large), ""}};
  ASSERT_EQ(NearNullSamples(logs[0].log, 0.5), 0u);  // the construction, checked on the log
  // The P valve benched (u = 0 at 13 pressures over 1.1-6.9 bar: every band), N not.
  rig::FlowBenchOptions bench_options;
  const std::vector<NamedFlow> flows{
      {"bench_P", rig::RecordFlowBench(params, rig::Chamber::kP, bench_options), FlowChamber::kP, ""}};
  const model::Model initial = rig::NominalModelOf(params);

  IdentifyOptions off;
  off.coverage.enabled = false;
  const IdentifyResult without = Identify(logs, initial, flows, off);
  const IdentifyResult with = Identify(logs, initial, flows, IdentifyOptions{});
  ASSERT_TRUE(with.ok()) << with.message;
  ASSERT_TRUE(without.ok()) << without.message;
  EXPECT_FALSE(without.coverage.assessed);
  ASSERT_TRUE(with.coverage.assessed) << with.coverage.operating;
  for (const CoverageFinding& f : with.coverage.uncovered) std::printf("  %s\n", f.text.c_str());
  std::printf("  %s\n  %s\n", with.coverage.widening.c_str(), with.coverage.suggestion.c_str());

  // The paper's trajectory holds 3 of its 4.56 s, where the loop rests at the valves' null.
  EXPECT_TRUE(NearNullFinding(with.coverage, 1));
  EXPECT_TRUE(with.coverage.uncovered_near_null[1]);
  EXPECT_FALSE(with.coverage.uncovered_near_null[0]);  // the bench covers chamber P there
  for (const CoverageFinding& f : with.coverage.uncovered)
    if (f.input == InputBin::kNearNull) {
      EXPECT_EQ(f.log_share, 0.0);
      EXPECT_GE(f.operating_share, IdentifyOptions{}.coverage.decisive_share);
      EXPECT_NE(f.text.find("chamber N, |u| < 0.5 V, "), std::string::npos) << f.text;
    }
  // The rule: phi_rel = min(0.95, max(2 x the covered envelope, the default box's 0.15)).
  EXPECT_LT(without.box.phi_rel, 0.95);
  EXPECT_DOUBLE_EQ(with.box.phi_rel,
                   std::min(0.95, std::max(2.0 * without.box.phi_rel, model::UncertaintyBox{}.phi_rel)));
  EXPECT_GT(with.box.phi_rel, without.box.phi_rel);
  // The same rule on the absolute bound (--phi-bound absolute): phi_abs = max(2 x the covered
  // envelope, the default box's 0.15 x the peak |phi| of the fitted model over [exhaust, supply]).
  IdentifyOptions absolute, absolute_off;
  absolute.phi_bound = absolute_off.phi_bound = PhiBound::kAbsolute;
  absolute_off.coverage.enabled = false;
  const IdentifyResult abs_without = Identify(logs, initial, flows, absolute_off);
  const IdentifyResult abs_with = Identify(logs, initial, flows, absolute);
  ASSERT_TRUE(abs_with.ok() && abs_without.ok()) << abs_with.message << abs_without.message;
  const double peak = std::max(PeakLeakage(abs_with.model, abs_with.model.flow.P.phi_kg_per_s),
                               PeakLeakage(abs_with.model, abs_with.model.flow.N.phi_kg_per_s));
  EXPECT_EQ(abs_without.box.phi_rel, 0.0);
  EXPECT_EQ(abs_with.box.phi_rel, 0.0);
  EXPECT_GT(abs_without.box.phi_abs_kg_per_s, 0.0);
  EXPECT_DOUBLE_EQ(abs_with.box.phi_abs_kg_per_s,
                   std::max(2.0 * abs_without.box.phi_abs_kg_per_s, model::UncertaintyBox{}.phi_rel * peak));
  EXPECT_EQ(with.box.phi_abs_kg_per_s, 0.0);  // the relative default claims no absolute part
  // Chamber N has no bench and no near-null sample: its own bound is not 0 but the default box's
  // 0.15 x its peak |phi| (the box's is the larger of the chambers').
  const double peak_N = PeakLeakage(abs_without.model, abs_without.model.flow.N.phi_kg_per_s);
  EXPECT_GE(abs_without.box.phi_abs_kg_per_s, model::UncertaintyBox{}.phi_rel * peak_N * (1 - 1e-12));
  EXPECT_EQ(with.model.fit.at("coverage").at("uncovered_near_null"), nlohmann::json::array({"N"}));

  // The suggestion, run: its dither and hold, 30 s instead of its 60 to keep the test short.
  const std::string& s = with.coverage.suggestion;
  const auto at = s.find("pneumo-rig record --experiment holds");
  ASSERT_NE(at, std::string::npos) << s;
  double dither_V = 0.0, hold_ms = 0.0;
  ASSERT_EQ(std::sscanf(s.c_str() + at, "pneumo-rig record --experiment holds --dither-V %lf --hold-ms %lf",
                        &dither_V, &hold_ms), 2) << s;
  EXPECT_DOUBLE_EQ(dither_V, 0.3);
  EXPECT_DOUBLE_EQ(hold_ms, 40.0);
  std::vector<NamedLog> more = logs;
  more.push_back({"holds", rig::RecordTrackingExperiment(
                               params, rig::HoldsExperiment(30.0, dither_V, 1e-3 * hold_ms,
                                                            params.sample_time_s, 4)), ""});
  // Holds of 1-3 s against moves of 0.4-2 s: at least a third of the log near null.
  EXPECT_GT(NearNullSamples(more[1].log, 0.5), more[1].log.size() / 3);
  const IdentifyResult covered = Identify(more, initial, flows, IdentifyOptions{});
  ASSERT_TRUE(covered.ok()) << covered.message;
  for (const CoverageFinding& f : covered.coverage.uncovered) std::printf("  after: %s\n", f.text.c_str());
  EXPECT_FALSE(NearNullFinding(covered.coverage, 0));
  EXPECT_FALSE(NearNullFinding(covered.coverage, 1));
  EXPECT_FALSE(covered.coverage.uncovered_near_null[1]);
}

}  // namespace
}  // namespace pneumo::identify
