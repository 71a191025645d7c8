// pneumo tune as a user runs it: the gains file says where eq. 18 proves convergence and where
// the spec was shown to hold, check-gains prints both, and pneumo-run drives the bench with
// gains that were shown (validated over the whole box) though not proven.
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/json_io.hpp"
#include "support/run_command.hpp"
#include "support/test_dir.hpp"

namespace pneumo::tune {
namespace {

using ::testing::HasSubstr;
using test::Output;
using test::RunCommand;

const std::string kPneumo = PNEUMO_BINARY_DIR "/apps/pneumo";
const std::string kRun = PNEUMO_BINARY_DIR "/apps/pneumo-run";
const std::string kData = PNEUMO_SOURCE_DIR "/data";

TEST(TuneCli, ShownButNotProvenGainsRunOnTheBench) {
  const auto dir = test::FreshTestDir("pneumo_tune_cli");
  const std::string gains = (dir / "gains.json").string();
  const Output t = RunCommand(kPneumo + " tune " + kData + "/identified_model.json --box " + kData +
                              "/identified_box.json --mass-range 15:50 --threads 2 -o " + gains);
  ASSERT_EQ(t.exit_code, 0) << t.out;
  EXPECT_THAT(t.out, HasSubstr("proven (eq. 18, certified bounds): nowhere"));
  EXPECT_THAT(t.out, HasSubstr("shown (Monte Carlo of the sampled plant): PASS"));

  const model::Gains g = model::ReadGains(gains);
  EXPECT_FALSE(g.certificate.at("holds").get<bool>());
  EXPECT_EQ(g.certificate.at("box_fraction").get<double>(), 0.0);
  EXPECT_TRUE(g.validation.at("passed").get<bool>());
  // The envelope is recorded: 15-50 kg, on the paper's trajectory.
  EXPECT_EQ(g.tuning.at("envelope").at("mass_range_kg"), nlohmann::json({15.0, 50.0}));
  EXPECT_DOUBLE_EQ(g.model.mechanics.mass_kg, 32.5);
  EXPECT_EQ(g.validation.at("trajectory"), g.tuning.at("envelope").at("trajectory"));

  const Output c = RunCommand(kPneumo + " check-gains " + gains);
  EXPECT_EQ(c.exit_code, 1) << c.out;  // eq. 18 does not hold
  EXPECT_THAT(c.out, HasSubstr("proven (eq. 18, certified bounds): nowhere"));
  EXPECT_THAT(c.out, HasSubstr("shown (Monte Carlo of the sampled plant): PASS"));
  EXPECT_THAT(c.out, ::testing::Not(HasSubstr("verified")));

  const Output r = RunCommand(kRun + " " + gains + " --bench sim");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("completed"));
}

TEST(TuneCli, ProvenButNotShownGainsAreRefusedByTheBench) {
  const auto dir = test::FreshTestDir("pneumo_tune_cli_proven");
  const std::string box = (dir / "box.json").string(), gains = (dir / "gains.json").string();
  {
    std::ofstream f(box);
    f << R"({"schema": "pneumo.box/1", "viscous_rel": 0.03, "dry_friction_rel": 0.135,
             "phi_rel": 0.0225, "psi_rel": 0.0075, "mass_rel": 0.075,
             "dry_friction_rate_N_per_s": 300.0})";
  }
  const Output s = RunCommand(kPneumo + " synthesize " + kData + "/nominal_model.json --box " + box +
                              " --trajectory " + kData + "/trajectory_gentle.json --domain tube -o " + gains);
  ASSERT_EQ(s.exit_code, 0) << s.out;
  // Proven over its small box, then validated over Table I, where it fails.
  const Output v = RunCommand(kPneumo + " validate " + gains + " --box " + kData + "/box_table1.json --runs 50");
  ASSERT_EQ(v.exit_code, 1) << v.out;
  const Output c = RunCommand(kPneumo + " check-gains " + gains);
  EXPECT_EQ(c.exit_code, 0) << c.out;  // eq. 18 holds on its box
  EXPECT_THAT(c.out, HasSubstr("proven (eq. 18, certified bounds): on 1 of the box"));
  EXPECT_THAT(c.out, HasSubstr("shown (Monte Carlo of the sampled plant): FAIL"));
  const Output r = RunCommand(kRun + " " + gains + " --bench sim");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("/validation/passed is false"));
}

}  // namespace
}  // namespace pneumo::tune
