// One CLI convention across pneumo, pneumo-rig and pneumo-run (issue 13): --version everywhere,
// --threads 0 meaning all cores in every command, defaults in --help, --json whose stdout is the
// JSON alone and says what the written files say, JUnit files that fail exactly when the exit
// code does.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pneumo/model/json_io.hpp"
#include "support/run_command.hpp"
#include "support/test_dir.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using pneumo::test::Output;
using pneumo::test::RunCommand;
using pneumo::test::RunCommandSplit;
using pneumo::test::SplitOutput;

const std::string kPneumo = PNEUMO_BINARY_DIR "/apps/pneumo";
const std::string kRig = PNEUMO_BINARY_DIR "/apps/pneumo-rig";
const std::string kRun = PNEUMO_BINARY_DIR "/apps/pneumo-run";
const std::string kData = PNEUMO_SOURCE_DIR "/data";

// The top-level failure count of a JUnit file: <testsuites ... failures="N">.
int JUnitFailures(const std::string& path) {
  std::ifstream f(path);
  const std::string xml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  // (String search, not <regex>: GCC 12's <regex> trips -Wmaybe-uninitialized under ASan.)
  const std::size_t tag = xml.find("<testsuites ");
  if (tag == std::string::npos) return -1;
  const std::size_t end = xml.find('>', tag);
  const std::size_t at = xml.find(" failures=\"", tag);
  if (at == std::string::npos || at > end) return -1;
  const std::size_t digits = at + 11;
  if (digits >= xml.size() || !std::isdigit(static_cast<unsigned char>(xml[digits]))) return -1;
  return std::stoi(xml.substr(digits));
}

// 15 % of Table I, as in cli_test.cpp: small enough for the hand-tuned gains to run quickly.
std::string WriteSmallBox(const std::filesystem::path& dir) {
  const std::string box = (dir / "box.json").string();
  std::ofstream(box) << R"({"schema": "pneumo.box/1", "viscous_rel": 0.03, "dry_friction_rel": 0.135,
      "phi_rel": 0.0225, "psi_rel": 0.0075, "mass_rel": 0.075, "dry_friction_rate_N_per_s": 300.0})";
  return box;
}

TEST(CliConvention, VersionOnAllThreePrograms) {
  for (const std::string& program : {kPneumo, kRig, kRun}) {
    const Output r = RunCommand(program + " --version");
    EXPECT_EQ(r.exit_code, 0) << program << "\n" << r.out;
    EXPECT_EQ(r.out, std::string(PNEUMO_VERSION) + "\n") << program;
  }
}

// Each command parses --threads 0 and goes on to fail on something else, later (an output under
// a regular file); --threads -1 is refused naming the flag, so the check can tell them apart.
TEST(CliConvention, ThreadsZeroIsAcceptedByEveryCommand) {
  const auto dir = pneumo::test::FreshTestDir("pneumo_cli_convention");
  const std::string nowhere = kData + "/spec_default.json/out";  // a regular file is no directory
  const std::string logs = kData + "/logs/tracking_17kg.csv " + kData + "/logs/tracking_27kg.csv";
  const std::vector<std::string> commands = {
      " identify " + logs + " --initial " + kData + "/nominal_model.json -o " + nowhere + ".json",
      " synthesize " + kData + "/nominal_model.json -o " + nowhere + ".json",
      " tune " + kData + "/identified_model.json --box " + kData + "/identified_box.json -o " + nowhere + ".json",
      " pipeline " + logs + " --initial " + kData + "/nominal_model.json -o " + nowhere,
      " validate " + kData + "/gains_hand_tuned.json --box " + WriteSmallBox(dir) + " --runs 0 --junit " + nowhere +
          ".xml --no-write",
  };
  for (const std::string& command : commands) {
    const Output zero = RunCommand(kPneumo + command + " --threads 0");
    EXPECT_EQ(zero.exit_code, 2) << command << "\n" << zero.out;
    EXPECT_THAT(zero.out, Not(HasSubstr("--threads"))) << command;
    EXPECT_THAT(zero.out, HasSubstr("spec_default.json")) << command;  // the output's error
    const Output negative = RunCommand(kPneumo + command + " --threads -1");
    EXPECT_EQ(negative.exit_code, 2) << command;
    EXPECT_THAT(negative.out, HasSubstr("--threads")) << command << "\n" << negative.out;
  }
  // check-gains writes nothing: it runs, on all cores, and says what it always says.
  const Output c = RunCommand(kPneumo + " check-gains " + kData + "/gains_paper.json --box " + kData +
                              "/box_table1.json --domain paper --threads 0");
  EXPECT_EQ(c.exit_code, 1) << c.out;
  EXPECT_THAT(c.out, HasSubstr("K_m alpha_m - C"));
  EXPECT_THAT(c.out, HasSubstr("the conditions do NOT hold"));
}

TEST(CliConvention, HelpShowsTheDefaults) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {kPneumo + " identify --help", "--threads INT:INT in [0 - 256]=2"},
      {kPneumo + " identify --help", "--dead-volumes TEXT:{auto,free,fixed}=fixed"},
      {kPneumo + " synthesize --help", "--u-max FLOAT:POSITIVE:IN [0.001, 1000]=10"},
      {kPneumo + " synthesize --help", "--domain TEXT:{paper,tube}=tube"},
      {kPneumo + " check-gains --help", "--domain TEXT:{paper,tube}=tube"},
      {kPneumo + " tune --help", "--domain TEXT:{paper,tube}=tube"},
      {kPneumo + " pipeline --help", "--domain TEXT:{paper,tube}=tube"},
      {kPneumo + " pipeline --help", "--budget UINT:NOT NEGATIVE:UINT in [1 - 100000000]=60000"},
      // identify's own options, one definition: the same choices and defaults as identify's
      {kPneumo + " pipeline --help", "--dead-volumes TEXT:{auto,free,fixed}=fixed"},
      {kPneumo + " pipeline --help", "--phi-bound TEXT:{relative,absolute}=relative"},
      {kPneumo + " validate --help", "--runs UINT:NOT NEGATIVE:UINT in [0 - 10000000]=1000"},
      {kPneumo + " validate --help", "--sampling TEXT:{lhs,uniform}=lhs"},
      {kPneumo + " simulate --help", "--plant TEXT:{model,rig}=model"},
      {kRig + " record --help", "--duration FLOAT:POSITIVE:IN [0, 86400]=30"},
      {kRun + " --help", "--rt-priority INT:INT in [1 - 99]=80"},
  };
  for (const auto& [command, line] : cases) {
    const Output r = RunCommand(command);
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_THAT(r.out, HasSubstr(line)) << command;
  }
  EXPECT_THAT(RunCommand(kPneumo + " identify --help").out, Not(HasSubstr("=[]")));
}

// validate --json: stdout is one JSON object, the validation block as written into the gains
// file, and the JUnit file fails exactly when the exit code is 1. 10 random runs + 129: no
// failure can bound the failure probability below 1 - 0.05^(1/139) = 0.0213 > 0.01, so the
// verdict fails; 300 + 129 runs bound it by 1 - 0.05^(1/429) = 0.0070 and the verdict passes.
TEST(CliConvention, ValidateJsonIsTheBlockItWritesAndJUnitAgreesWithTheExitCode) {
  const auto dir = pneumo::test::FreshTestDir("pneumo_cli_convention");
  const std::string gains = (dir / "gains.json").string(), junit = (dir / "validate.xml").string();
  std::filesystem::copy_file(kData + "/gains_hand_tuned.json", gains);
  const std::string box = WriteSmallBox(dir);
  for (const auto& [runs, expected_bound] : {std::pair{10, 1 - std::pow(0.05, 1.0 / 139)},
                                             std::pair{300, 1 - std::pow(0.05, 1.0 / 429)}}) {
    const SplitOutput r = RunCommandSplit(kPneumo + " validate " + gains + " --box " + box + " --runs " +
                                              std::to_string(runs) + " --junit " + junit + " --json",
                                          (dir / "stderr.txt").string());
    ASSERT_NE(r.exit_code, 2) << r.err;
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
    EXPECT_THAT(r.err, HasSubstr("verdict: "));  // the text, on stderr
    const pneumo::model::Gains written = pneumo::model::ReadGains(gains);
    EXPECT_EQ(j.at("validation"), written.validation);
    EXPECT_EQ(j.at("runs").get<std::size_t>(), 129u + static_cast<std::size_t>(runs));
    EXPECT_EQ(j.at("failures").get<std::size_t>(), 0u) << "the hand-tuned gains meet the spec over this box";
    EXPECT_NEAR(j.at("failure_probability_upper").get<double>(), expected_bound, 1e-9);
    EXPECT_EQ(j.at("passed").get<bool>(), runs == 300);
    EXPECT_EQ(j.at("junit"), junit);
    EXPECT_EQ(r.exit_code, j.at("passed").get<bool>() ? 0 : 1);
    EXPECT_EQ(JUnitFailures(junit) > 0, r.exit_code != 0) << runs << " runs";
  }
}

// The pipeline with a spec no gains can meet (0.1 mm), a small budget and one random run: it
// exits 1, its junit.xml fails (the tuned gains pass on part of the box only, and validation
// fails), and --json says the same as the files.
TEST(CliConvention, PipelineJsonAndJUnitAgreeWithTheExitCode) {
  const auto dir = pneumo::test::FreshTestDir("pneumo_cli_convention");
  const std::string spec = (dir / "spec.json").string(), out = (dir / "out").string();
  std::ofstream(spec) << R"({"schema": "pneumo.spec/1", "rules": [
      {"name": "tight", "metric": "max_error_m", "max": 0.0001}]})";
  const SplitOutput r = RunCommandSplit(
      kPneumo + " pipeline " + kData + "/logs/tracking_17kg.csv " + kData + "/logs/tracking_27kg.csv --initial " +
          kData + "/nominal_model.json --flow " + kData + "/flow_bench_P.csv " + kData +
          "/flow_bench_N.csv --spec " + spec + " --budget 300 --runs 1 --json -o " + out,
      (dir / "stderr.txt").string());
  ASSERT_EQ(r.exit_code, 1) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  EXPECT_THAT(r.err, HasSubstr("== identify"));
  EXPECT_FALSE(j.at("passed").get<bool>());
  EXPECT_EQ(j.at("exit_code").get<int>(), 1);
  const int failures = JUnitFailures(out + "/junit.xml");
  EXPECT_GT(failures, 0);
  EXPECT_EQ(j.at("junit_failures").get<int>(), failures);
  const pneumo::model::Gains gains = pneumo::model::ReadGains(out + "/gains.json");
  EXPECT_EQ(j.at("validation"), gains.validation);
  EXPECT_FALSE(j.at("steps").at("tune").at("passed").get<bool>());
  EXPECT_EQ(j.at("steps").at("tune").at("failure"), gains.tuning.at("failure"));
  EXPECT_EQ(j.at("files").at("gains"), out + "/gains.json");
  std::ifstream f(out + "/junit.xml");
  const std::string xml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_THAT(xml, HasSubstr("<failure message=\"the tuned gains pass over "));
  EXPECT_THAT(xml, HasSubstr("name=\"tight\""));
}

}  // namespace
