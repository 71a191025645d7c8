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

  // validate reruns what the validation covered (the certificate's box_fraction is 0).
  const Output v = RunCommand(kPneumo + " validate " + gains + " --no-write");
  EXPECT_EQ(v.exit_code, 0) << v.out;
  EXPECT_THAT(v.out, HasSubstr("box: the validation block's box"));
  EXPECT_THAT(v.out, HasSubstr("(true mass 15.0-50.0 kg)"));
  EXPECT_THAT(v.out, HasSubstr("verdict: PASS: 0 of 1129 runs fail"));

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

// A spec no gains can meet (0.1 mm): the tuning says so, with the largest box fraction on which
// its gains pass and the worst run with the rule that binds; --json carries the same.
TEST(TuneCli, WhenNoGainsPassItSaysWhereTheyDoAndWhatBinds) {
  const auto dir = test::FreshTestDir("pneumo_tune_cli_fail");
  const std::string spec = (dir / "spec.json").string(), gains = (dir / "gains.json").string();
  {
    std::ofstream f(spec);
    f << R"({"schema": "pneumo.spec/1", "rules": [
             {"name": "tight", "metric": "max_error_m", "max": 0.0001}]})";
  }
  const std::string base = kPneumo + " tune " + kData + "/identified_model.json --box " + kData +
                           "/identified_box.json --spec " + spec + " --budget 1500 --runs 20 -o " + gains;
  const Output t = RunCommand(base);
  ASSERT_EQ(t.exit_code, 1) << t.out;
  EXPECT_THAT(t.out, HasSubstr("no tuned gains pass over the whole box: they pass on"));
  EXPECT_THAT(t.out, HasSubstr("the rule that binds is tight"));
  const model::Gains g = model::ReadGains(gains);  // written either way, with the failure
  EXPECT_FALSE(g.validation.at("passed").get<bool>());
  const nlohmann::json& f = g.tuning.at("failure");
  EXPECT_EQ(f.at("binding_rule"), "tight");
  EXPECT_GT(f.at("worst_excess").get<double>(), 1.0);
  const double fraction = f.at("passing_box_fraction").get<double>();
  EXPECT_GE(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  EXPECT_LE(g.tuning.at("simulations").get<std::size_t>(), 1500u + 153u);

  const Output j = RunCommand(base + " --json");
  ASSERT_EQ(j.exit_code, 1) << j.out;
  const nlohmann::json out = nlohmann::json::parse(j.out.substr(j.out.find('{')));
  EXPECT_FALSE(out.at("validation_passed").get<bool>());
  EXPECT_EQ(out.at("controller").at("alpha_m"), g.controller.alpha_m);  // deterministic
  EXPECT_EQ(out.at("tuning").at("failure").at("binding_rule"), "tight");
}

// The main job's chain on the paper's trajectory, as a user runs it: identify -> synthesize (no
// gains exist there) -> tune -> validate over the identified box with a 15-50 kg envelope.
TEST(PipelineCli, PaperTrajectoryPassesOverTheWholeBoxAndTheEnvelope) {
  const auto dir = test::FreshTestDir("pneumo_pipeline_paper");
  const Output p = RunCommand(kPneumo + " pipeline " + kData + "/logs/tracking_17kg.csv " + kData +
                              "/logs/tracking_27kg.csv --initial " + kData + "/nominal_model.json --flow " +
                              kData + "/flow_bench_P.csv " + kData + "/flow_bench_N.csv --mass-range 15:50 -o " +
                              dir.string());
  EXPECT_EQ(p.exit_code, 0) << p.out;
  EXPECT_THAT(p.out, HasSubstr("pipeline: PASS"));
  const model::Gains g = model::ReadGains((dir / "gains.json").string());
  EXPECT_TRUE(g.validation.at("passed").get<bool>());
  EXPECT_EQ(g.validation.at("runs").get<std::size_t>(), 1129u);
  const model::UncertaintyBox validated = model::ReadBox((dir / "envelope_box.json").string());
  EXPECT_NEAR(g.model.mechanics.mass_kg * (1 - validated.mass_rel), 15.0, 1e-9);
  EXPECT_NEAR(g.model.mechanics.mass_kg * (1 + validated.mass_rel), 50.0, 1e-9);
  const model::UncertaintyBox identified = model::ReadBox((dir / "box.json").string());
  EXPECT_EQ(validated.dry_friction_rel, identified.dry_friction_rel);  // the rest as identified
  EXPECT_EQ(validated.phi_rel, identified.phi_rel);
}

}  // namespace
}  // namespace pneumo::tune
