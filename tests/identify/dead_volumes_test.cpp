// Dead volumes with --dead-volumes auto: estimated when the logs determine them, else fixed at the initial
// model's with the reason. Against the virtual rig's own volumes (1e-5 m^3 each) and its k (1.2).
#include <cmath>
#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/identify/identify.hpp"
#include "pneumo/rig/experiments.hpp"
#include "rig_support.hpp"

namespace pneumo::identify {
namespace {

using ::testing::HasSubstr;

IdentifyOptions Auto() {
  IdentifyOptions o;
  o.dead_volumes = DeadVolumes::kAuto;
  return o;
}

// The datasheet model with dead volumes three times too large: fixed there, k absorbs the error.
model::Model WrongVolumes(const rig::RigParams& params) {
  model::Model m = test::PerturbedInitial(params);
  m.geometry.dead_volume_P_m3 *= 3.0;
  m.geometry.dead_volume_N_m3 *= 3.0;
  return m;
}

TEST(IdentifyDeadVolumes, AutoEstimatesThemWhenTheLogsDetermineThem) {
  const rig::RigParams params = rig::DefaultRigParams();
  const std::vector<NamedLog> logs = {test::RigTrackingLog(params, 17.0, 1.0, 12.0, 21),
                                      test::RigTrackingLog(params, 37.0, 1.0, 12.0, 22)};
  const IdentifyResult r =
      Identify(logs, WrongVolumes(params), test::RigFlowBench(params), Auto());
  ASSERT_TRUE(r.ok()) << r.message;
  std::printf("%s; k %.4f, V0 %.3g / %.3g\n", r.dead_volumes_note.c_str(), r.model.gas.polytropic_k,
              r.model.geometry.dead_volume_P_m3, r.model.geometry.dead_volume_N_m3);
  EXPECT_TRUE(r.dead_volumes_estimated) << r.dead_volumes_note;
  EXPECT_THAT(r.dead_volumes_note, HasSubstr("estimated: the logs determine them (sd "));
  const model::Geometry& g = r.model.geometry;
  EXPECT_NEAR(g.dead_volume_P_m3, params.geometry.dead_volume_P_m3, 0.25 * params.geometry.dead_volume_P_m3);
  EXPECT_NEAR(g.dead_volume_N_m3, params.geometry.dead_volume_N_m3, 0.25 * params.geometry.dead_volume_N_m3);
  EXPECT_NEAR(r.model.gas.polytropic_k, params.gas.polytropic_k, 0.03 * params.gas.polytropic_k);
  EXPECT_EQ(r.model.fit.at("dead_volumes").at("mode"), "auto");
}

// Motion within +-1 cm of mid-stroke: the chamber volumes barely change, so V0 and k are one
// direction for the data. Auto must not trust that estimate.
TEST(IdentifyDeadVolumes, AutoFixesThemWithTheReasonWhenTheLogsDoNotDetermineThem) {
  const rig::RigParams params = rig::DefaultRigParams();
  const std::vector<NamedLog> logs = {
      test::RigTrackingLog(params, 17.0, 1.0, 12.0, 31, /*amplitude_m=*/0.01),
      test::RigTrackingLog(params, 37.0, 1.0, 12.0, 32, /*amplitude_m=*/0.01)};
  const model::Model initial = test::PerturbedInitial(params);
  const IdentifyResult r = Identify(logs, initial, test::RigFlowBench(params), Auto());
  std::printf("%s\n", r.dead_volumes_note.c_str());
  EXPECT_FALSE(r.dead_volumes_estimated) << r.dead_volumes_note;
  EXPECT_THAT(r.dead_volumes_note, HasSubstr("fixed at the initial model's 1e-05 / 1e-05 m^3: "
                                             "the logs do not determine them"));
  EXPECT_DOUBLE_EQ(r.model.geometry.dead_volume_P_m3, initial.geometry.dead_volume_P_m3);
  EXPECT_DOUBLE_EQ(r.model.geometry.dead_volume_N_m3, initial.geometry.dead_volume_N_m3);
}

TEST(IdentifyDeadVolumes, FixedOnRequestStayFixed) {
  const rig::RigParams params = rig::DefaultRigParams();
  const std::vector<NamedLog> logs = {test::RigTrackingLog(params, 27.0, 1.0, 8.0, 41)};
  const model::Model initial = WrongVolumes(params);
  IdentifyOptions options;
  options.dead_volumes = DeadVolumes::kFixed;
  const IdentifyResult r = Identify(logs, initial, test::RigFlowBench(params), options);
  EXPECT_FALSE(r.dead_volumes_estimated);
  EXPECT_THAT(r.dead_volumes_note, HasSubstr("(--dead-volumes fixed)"));
  EXPECT_DOUBLE_EQ(r.model.geometry.dead_volume_P_m3, initial.geometry.dead_volume_P_m3);
}

}  // namespace
}  // namespace pneumo::identify
