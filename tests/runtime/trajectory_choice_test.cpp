// pneumo-run drives the trajectory the gains were validated on, and refuses another unless told.
#include "pneumo/runtime/trajectory_choice.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "runtime/runtime_test_support.hpp"

namespace pneumo::runtime {
namespace {

using ::testing::HasSubstr;

model::Trajectory Gentle() {
  return model::Trajectory(0.0, {{model::Segment::Kind::kHold, 0.5, 0.0},
                                 {model::Segment::Kind::kMove, 2.0, 0.05},
                                 {model::Segment::Kind::kHold, 1.0, 0.0}});
}

model::Gains ValidatedOn(const model::Trajectory& t) {
  model::Gains g = test::CertifiedGains();
  g.validation["trajectory"] = model::ToJson(t);  // the trajectory is not part of the binding
  return g;
}

TEST(TrajectoryChoice, WithoutATrajectoryRunsTheValidatedOne) {
  const TrajectoryChoice c =
      ChooseTrajectory(ValidatedOn(Gentle()), "gains.json", std::nullopt, "", false);
  EXPECT_EQ(c.source, "validated");
  EXPECT_TRUE(model::SameSegments(c.trajectory, Gentle()));
}

TEST(TrajectoryChoice, WithoutEitherRunsThePapers) {
  const TrajectoryChoice c =
      ChooseTrajectory(test::CertifiedGains(), "gains.json", std::nullopt, "", false);
  EXPECT_EQ(c.source, "paper");
  EXPECT_TRUE(model::SameSegments(c.trajectory, model::PaperTrajectory()));
}

TEST(TrajectoryChoice, TheValidatedOneGivenAgainIsAccepted) {
  const TrajectoryChoice c =
      ChooseTrajectory(ValidatedOn(Gentle()), "gains.json", Gentle(), "gentle.json", false);
  EXPECT_EQ(c.source, "given");
}

TEST(TrajectoryChoice, AnotherOneIsRefusedUnlessAllowed) {
  try {
    (void)ChooseTrajectory(ValidatedOn(Gentle()), "gains.json", model::PaperTrajectory(),
                           "paper.json", false);
    FAIL() << "accepted";
  } catch (const model::FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("paper.json: the gains gains.json were validated on another "
                                    "trajectory (/validation/trajectory)"));
    EXPECT_THAT(e.what(), HasSubstr("--allow-other-trajectory"));
  }
  const TrajectoryChoice c = ChooseTrajectory(ValidatedOn(Gentle()), "gains.json",
                                              model::PaperTrajectory(), "paper.json", true);
  EXPECT_EQ(c.source, "other");
  EXPECT_TRUE(model::SameSegments(c.trajectory, model::PaperTrajectory()));
}

TEST(TrajectoryChoice, ABrokenValidatedTrajectoryNamesItsField) {
  model::Gains g = test::CertifiedGains();
  g.validation["trajectory"] = {{"schema", "pneumo.trajectory/1"}, {"segments", 3}};
  try {
    (void)ChooseTrajectory(g, "gains.json", std::nullopt, "", false);
    FAIL() << "accepted";
  } catch (const model::FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gains.json: /validation/trajectory"));
  }
}

}  // namespace
}  // namespace pneumo::runtime
