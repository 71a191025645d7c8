// End-to-end: the CLIs as a user runs them.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "support/run_command.hpp"
#include "support/test_dir.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using pneumo::test::Output;
using pneumo::test::RunCommand;

const std::string kPneumo = PNEUMO_BINARY_DIR "/apps/pneumo";
const std::string kRig = PNEUMO_BINARY_DIR "/apps/pneumo-rig";
const std::string kData = PNEUMO_SOURCE_DIR "/data";

std::filesystem::path TempDir() { return pneumo::test::FreshTestDir("pneumo_cli"); }

TEST(SimulateCommand, PrintsMetricsAsJsonForTheSampleGains) {
  const Output r = RunCommand(kPneumo + " simulate " + kData + "/gains_hand_tuned.json --json --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("samples").get<int>(), 1141);  // the paper trajectory at 4 ms
  // The paper's rig reached 2.12 mm max and 86 um steady state; its own model must not be worse.
  EXPECT_LT(j.at("max_error_m").get<double>(), 2.12e-3);
  EXPECT_LT(j.at("steady_state_error_m").get<double>(), 86e-6);
  EXPECT_EQ(j.at("plant").get<std::string>(), "model");
}

TEST(SimulateCommand, WritesTheRunAsALogWithReference) {
  const auto dir = TempDir();
  const std::string log = (dir / "run.csv").string();
  const Output r = RunCommand(kPneumo + " simulate " + kData + "/gains_hand_tuned.json --plant rig --mass 17 --log " + log);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("max |e| during moves"));
  const pneumo::model::RigLog read = pneumo::model::ReadLog(log);
  EXPECT_EQ(read.size(), 1141u);
  EXPECT_EQ(read.y_ref_m.size(), read.size());
  EXPECT_EQ(*read.mass_kg, 17.0);
}

TEST(SimulateCommand, ABadGainsFileIsOneLineNamingTheField) {
  const auto dir = TempDir();
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"({"schema": "pneumo.gains/0"})";
  const Output r = RunCommand(kPneumo + " simulate " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("bad.json"));
  EXPECT_THAT(r.out, HasSubstr("/schema"));
  EXPECT_THAT(r.out, HasSubstr("pneumo: "));
}

TEST(Cli, HelpShowsAnExample) {
  for (const std::string& cmd : {kPneumo + " simulate --help", kRig + " record --help",
                                 kRig + " flow --help"}) {
    const Output r = RunCommand(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_THAT(r.out, HasSubstr("xample")) << cmd;
  }
}

TEST(RigCommand, RecordsALogThatTheReaderAccepts) {
  const auto dir = TempDir();
  const std::string out = (dir / "rec.csv").string();
  const Output r = RunCommand(kRig + " record --experiment tracking --duration 4 --seed 9 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const pneumo::model::RigLog log = pneumo::model::ReadLog(out);
  EXPECT_EQ(log.size(), 1000u);  // 4 s at 4 ms: t = 0, 0.004, ..., 3.996 s
  EXPECT_FALSE(log.v_m_s.empty());
  EXPECT_FALSE(log.y_ref_m.empty());
}

}  // namespace

namespace {

// The runtime's log is a pneumo.log/1 that the identification accepts and fits (issue 6).
TEST(RuntimeLog, RoundTripsThroughIdentify) {
  const std::string run = PNEUMO_BINARY_DIR "/apps/pneumo-run";
  const auto dir = TempDir();
  const std::string log = (dir / "bench.csv").string(), model = (dir / "model.json").string();
  const Output r = RunCommand(run + " " + kData + "/gains_hand_tuned.json --bench sim --allow-unverified --log " + log);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const pneumo::model::RigLog read = pneumo::model::ReadLog(log);
  EXPECT_EQ(read.size(), 1141u);
  const Output id = RunCommand(kPneumo + " identify " + log + " --initial " + kData +
                               "/nominal_model.json -o " + model);
  ASSERT_EQ(id.exit_code, 0) << id.out;
  EXPECT_THAT(id.out, HasSubstr("converged"));
  EXPECT_TRUE(std::filesystem::exists(model));
}

}  // namespace

namespace {

TEST(Cli, ABadFlagIsExitCodeTwoWithOneLine) {
  const Output r = RunCommand(kPneumo + " simulate " + kData + "/gains_hand_tuned.json --plant moon");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("pneumo: "));
  EXPECT_THAT(r.out, HasSubstr("--plant"));
}

// NaN passes CLI11's range checks and "-5" wraps into an unsigned option: both are refused before
// any work, naming the flag and what was wrong.
TEST(Cli, NonFiniteAndNegativeValuesAreRefusedNamingTheFlag) {
  const std::string gains = kData + "/gains_hand_tuned.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" simulate " + gains + " --mass nan", "--mass: must be a finite number"},
      {" simulate " + gains + " --mass -3", "--mass: must be > 0"},
      {" simulate " + gains + " --seed -1", "--seed: must not be negative"},
      {" validate " + gains + " --runs -5 --no-write", "--runs: must not be negative"},
      {" validate " + gains + " --seed -1 --no-write", "--seed: must not be negative"},
      {" synthesize " + kData + "/nominal_model.json --u-max nan -o x.json", "--u-max: must be a finite number"},
      {" synthesize " + kData + "/nominal_model.json --gap inf -o x.json", "--gap: must be a finite number"},
      {" tune " + kData + "/identified_model.json --box " + kData + "/identified_box.json --sample-time nan -o x.json",
       "--sample-time: must be a finite number"},
      {" tune " + kData + "/identified_model.json --box " + kData + "/identified_box.json --budget -5 -o x.json",
       "--budget: must not be negative"},
      {" tune " + kData + "/identified_model.json --box " + kData + "/identified_box.json --noise-joins -1 -o x.json",
       "--noise-joins: must not be negative"},
      {" pipeline " + kData + "/logs/tracking_17kg.csv --initial " + kData + "/nominal_model.json --noise-joins -4 -o x",
       "--noise-joins: must not be negative"},
  };
  for (const auto& [args, message] : cases) {
    const Output r = RunCommand(kPneumo + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(message)) << args;
  }
}

// The issue's claim end to end: gains that synthesize certifies pass validate over the box they
// are certified for (15 % of Table I, on the gentle trajectory's tube, where eq. 18 has gains
// for the whole box), and the same gains fail over the whole of Table I, which they were not
// proven for: the Monte Carlo can tell the two apart.
TEST(SynthesizeThenValidate, CertifiedGainsPassOverTheirBoxAndFailOverTableI) {
  const auto dir = TempDir();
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
  EXPECT_EQ(pneumo::model::ReadGains(gains).certificate.at("box_fraction").get<double>(), 1.0) << s.out;
  EXPECT_EQ(pneumo::model::ReadGains(gains).certificate.at("binds").at("sha256"),
            pneumo::model::BoundSha256(pneumo::model::ReadGains(gains)));

  const Output v = RunCommand(kPneumo + " validate " + gains + " --runs 200 --no-write");
  EXPECT_EQ(v.exit_code, 0) << v.out;
  EXPECT_THAT(v.out, HasSubstr("trajectory: the certificate's"));
  EXPECT_THAT(v.out, HasSubstr("verdict: PASS: 0 of 329 runs fail"));

  const Output t1 = RunCommand(kPneumo + " validate " + gains + " --box " + kData +
                               "/box_table1.json --runs 50 --no-write");
  EXPECT_EQ(t1.exit_code, 1) << t1.out;
  EXPECT_THAT(t1.out, HasSubstr("verdict: FAIL"));
}

// Validating a validated file takes the block's box and says where it came from: the source
// the user gave (--box), once, however often the file is validated again.
TEST(ValidateCommand, RevalidatingKeepsTheBoxSourceOnce) {
  const auto dir = TempDir();
  const std::string gains = (dir / "gains.json").string(), box = kData + "/box_table1.json";
  std::filesystem::copy_file(kData + "/gains_hand_tuned.json", gains);
  const auto box_source = [&] {
    return pneumo::model::ReadGains(gains).validation.at("box_source").get<std::string>();
  };
  const Output first = RunCommand(kPneumo + " validate " + gains + " --runs 0 --box " + box);
  ASSERT_THAT(first.exit_code, ::testing::AnyOf(0, 1)) << first.out;
  EXPECT_EQ(box_source(), "--box " + box);
  const std::string once = "the validation block's box (--box " + box + ")";
  for (int again = 0; again < 2; ++again) {
    const Output r = RunCommand(kPneumo + " validate " + gains + " --runs 0");
    ASSERT_THAT(r.exit_code, ::testing::AnyOf(0, 1)) << r.out;
    EXPECT_THAT(r.out, HasSubstr("box: " + once + ": mass"));
    EXPECT_EQ(box_source(), once) << "after validating again " << again + 1 << " time(s)";
  }
}

// Gains edited after synthesis: check-gains recomputes the bounds for the new gains but says the
// file's certificate is stale and exits 1; validate says so before it reruns.
TEST(CheckGains, NoticesACertificateStaleAfterAnEdit) {
  const auto dir = TempDir();
  const std::string box = (dir / "box.json").string(), gains = (dir / "gains.json").string();
  std::ofstream(box) << R"({"schema": "pneumo.box/1", "viscous_rel": 0.03, "dry_friction_rel": 0.135,
      "phi_rel": 0.0225, "psi_rel": 0.0075, "mass_rel": 0.075, "dry_friction_rate_N_per_s": 300.0})";
  const Output s = RunCommand(kPneumo + " synthesize " + kData + "/nominal_model.json --box " + box +
                              " --trajectory " + kData + "/trajectory_gentle.json --domain tube -o " + gains);
  ASSERT_EQ(s.exit_code, 0) << s.out;
  const Output fresh = RunCommand(kPneumo + " check-gains " + gains);
  EXPECT_EQ(fresh.exit_code, 0) << fresh.out;
  EXPECT_THAT(fresh.out, Not(HasSubstr("STALE")));

  nlohmann::ordered_json j = nlohmann::ordered_json::parse(std::ifstream(gains));
  const double alpha_m = j["controller"]["alpha_m"].get<double>();
  j["controller"]["alpha_m"] = alpha_m * 1.25;
  std::ofstream(gains) << j.dump(2);
  const Output stale = RunCommand(kPneumo + " check-gains " + gains);
  EXPECT_EQ(stale.exit_code, 1) << stale.out;
  EXPECT_THAT(stale.out, HasSubstr("STALE (says nothing of these gains): " + gains +
                                   ": /certificate/binds: alpha_m was edited after certification"));
  EXPECT_THAT(stale.out, HasSubstr("the certificate block binds sha256 "));

  const Output v = RunCommand(kPneumo + " validate " + gains + " --runs 2 --no-write");
  EXPECT_THAT(v.out, HasSubstr("STALE (says nothing of these gains): " + gains +
                               ": /certificate/binds: alpha_m was edited after certification"));
}

TEST(Signing, KeygenSignVerifyAndATamperedFile) {
  const auto dir = TempDir();
  const std::string key = (dir / "ci").string(), gains = (dir / "gains.json").string();
  std::filesystem::copy_file(kData + "/gains_hand_tuned.json", gains);
  const Output k = RunCommand(kPneumo + " keygen " + key);
  ASSERT_EQ(k.exit_code, 0) << k.out;
  EXPECT_THAT(k.out, HasSubstr("ci.key (mode 0600"));
  EXPECT_EQ(RunCommand(kPneumo + " keygen " + key).exit_code, 2) << "never overwrites a key";

  const Output before = RunCommand(kPneumo + " verify " + gains + " --pub " + key + ".pub");
  EXPECT_EQ(before.exit_code, 1) << before.out;
  EXPECT_THAT(before.out, HasSubstr(gains + ": not signed"));
  const Output s = RunCommand(kPneumo + " sign " + gains + " --key " + key + ".key");
  ASSERT_EQ(s.exit_code, 0) << s.out;
  const Output good = RunCommand(kPneumo + " verify " + gains + " --pub " + key + ".pub");
  EXPECT_EQ(good.exit_code, 0) << good.out;
  EXPECT_THAT(good.out, HasSubstr(gains + ": good signature by key "));
  EXPECT_NO_THROW((void)pneumo::model::ReadGains(gains)) << "still a gains file";

  nlohmann::ordered_json j = nlohmann::ordered_json::parse(std::ifstream(gains));
  j["model"]["mechanics"]["mass_kg"] = 28.0;
  std::ofstream(gains) << j.dump(2);
  const Output bad = RunCommand(kPneumo + " verify " + gains + " --pub " + key + ".pub");
  EXPECT_EQ(bad.exit_code, 1) << bad.out;
  EXPECT_THAT(bad.out, HasSubstr("does not match the file: it was edited after signing"));
}

}  // namespace
