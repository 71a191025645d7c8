// An output that is also an input, or another output, is refused before any work: the input
// stays byte for byte as it was, and the command exits 2 naming the flag, the path and what
// else the path is (input_checks.hpp's CheckOutputsApart).
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/atomic_file.hpp"
#include "support/run_command.hpp"
#include "support/test_dir.hpp"

namespace {

using ::testing::HasSubstr;
using pneumo::test::Output;
using pneumo::test::RunCommand;
namespace fs = std::filesystem;

const std::string kPneumo = PNEUMO_BINARY_DIR "/apps/pneumo";
const std::string kData = PNEUMO_SOURCE_DIR "/data";

fs::path TempDir() { return pneumo::test::FreshTestDir("pneumo_outputs_apart"); }

std::string Read(const fs::path& path) { return pneumo::model::ReadWholeFile(path.string()); }

// A copy of the shipped file `name` in `dir`: the test's input, which must survive.
std::string Copy(const std::string& name, const fs::path& dir, const std::string& as) {
  fs::copy_file(kData + "/" + name, dir / as);
  return (dir / as).string();
}

void ExpectRefused(const std::string& command, const std::vector<std::string>& parts) {
  const Output r = RunCommand(command);
  EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.out;
  for (const std::string& p : parts) EXPECT_THAT(r.out, HasSubstr(p)) << command;
}

TEST(OutputsApart, ValidateRefusesAJUnitFileThatIsTheGainsFile) {
  const fs::path dir = TempDir();
  const std::string gains = Copy("gains_hand_tuned.json", dir, "gi.json");
  const std::string before = Read(gains);
  ExpectRefused(kPneumo + " validate " + gains + " --runs 10 --junit " + gains,
                {"--junit: " + gains + " is also the gains file being validated (an input): refusing to "
                 "overwrite it"});
  EXPECT_EQ(Read(gains), before);
}

// The same file by another name: a hard link and a path through "sub/..".
TEST(OutputsApart, ValidateComparesFilesByIdentityNotBySpelling) {
  const fs::path dir = TempDir();
  const std::string gains = Copy("gains_hand_tuned.json", dir, "gi.json");
  const std::string before = Read(gains);
  fs::create_hard_link(gains, dir / "link.json");
  ExpectRefused(kPneumo + " validate " + gains + " --runs 10 --junit " + (dir / "link.json").string(),
                {"--junit: ", "link.json is also the gains file being validated (an input)"});
  fs::create_directory(dir / "sub");
  ExpectRefused(kPneumo + " validate " + gains + " --runs 10 --junit " + (dir / "sub" / ".." / "gi.json").string(),
                {"is also the gains file being validated (an input)"});
  EXPECT_EQ(Read(gains), before);
}

TEST(OutputsApart, ValidateRefusesAJUnitFileInsideTheReportDirectory) {
  const fs::path dir = TempDir();
  const std::string gains = Copy("gains_hand_tuned.json", dir, "gains.json");
  const std::string before = Read(gains);
  const std::string report = (dir / "rep").string();
  ExpectRefused(kPneumo + " validate " + gains + " --runs 10 --report " + report + " --junit " + report +
                    "/report.md",
                {"--report: " + report + " contains " + report + "/report.md, where --junit writes (another "
                 "output)"});
  EXPECT_FALSE(fs::exists(report));  // nothing was written
  EXPECT_EQ(Read(gains), before);
}

TEST(OutputsApart, ValidateRefusesAReportDirectoryHoldingTheGainsFile) {
  const fs::path dir = TempDir();
  fs::create_directory(dir / "rep");
  const std::string gains = Copy("gains_hand_tuned.json", dir / "rep", "gains.json");
  const std::string before = Read(gains);
  ExpectRefused(kPneumo + " validate " + gains + " --runs 10 --report " + (dir / "rep").string(),
                {"--report: ", "contains " + gains + ", the gains file being validated (an input)"});
  EXPECT_EQ(Read(gains), before);
}

TEST(OutputsApart, ValidateRefusesAShardPartOverTheGainsFile) {
  const fs::path dir = TempDir();
  const std::string gains = Copy("gains_hand_tuned.json", dir, "gains.json");
  const std::string before = Read(gains);
  ExpectRefused(kPneumo + " validate " + gains + " --runs 10 --shard 0/2 -o " + gains,
                {"-o: " + gains + " is also the gains file being validated (an input)"});
  EXPECT_EQ(Read(gains), before);
}

TEST(OutputsApart, IdentifyRefusesAModelOverALogBeingFitted) {
  const fs::path dir = TempDir();
  const std::string log17 = Copy("logs/tracking_17kg.csv", dir, "my17.csv");
  const std::string log27 = Copy("logs/tracking_27kg.csv", dir, "my27.csv");
  const std::string before = Read(log27);
  ExpectRefused(kPneumo + " identify " + log17 + " " + log27 + " --initial " + kData + "/nominal_model.json --flow " +
                    kData + "/flow_bench_P.csv " + kData + "/flow_bench_N.csv -o " + log27,
                {"--output: " + log27 + " is also a log being fitted (an input): refusing to overwrite it"});
  EXPECT_EQ(Read(log27), before);
}

// Neither output exists yet: the two spellings name one file all the same.
TEST(OutputsApart, IdentifyRefusesTheBoxAndTheModelInOneFile) {
  const fs::path dir = TempDir();
  const std::string model = (dir / "same.json").string();
  ExpectRefused(kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " + kData +
                    "/nominal_model.json -o " + model + " --box-out " + dir.string() + "/./same.json",
                {"--box-out: ", "same.json is also where --output writes (another output)"});
  EXPECT_FALSE(fs::exists(model));
}

TEST(OutputsApart, IdentifyRefusesAModelOverTheInitialModel) {
  const fs::path dir = TempDir();
  const std::string initial = Copy("nominal_model.json", dir, "initial.json");
  const std::string before = Read(initial);
  ExpectRefused(kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " + initial + " -o " + initial,
                {"--output: " + initial + " is also the --initial model (an input)"});
  EXPECT_EQ(Read(initial), before);
}

TEST(OutputsApart, SynthesizeTuneAndSimulateRefuseAnOutputOverTheirInput) {
  const fs::path dir = TempDir();
  const std::string model = Copy("nominal_model.json", dir, "model.json");
  const std::string box = Copy("box_table1.json", dir, "box.json");
  const std::string gains = Copy("gains_hand_tuned.json", dir, "gains.json");
  const std::string model_before = Read(model), box_before = Read(box), gains_before = Read(gains);
  ExpectRefused(kPneumo + " synthesize " + model + " --box " + box + " -o " + model,
                {"--output: " + model + " is also the model file (an input)"});
  ExpectRefused(kPneumo + " tune " + model + " --box " + box + " -o " + box,
                {"--output: " + box + " is also the --box file (an input)"});
  ExpectRefused(kPneumo + " simulate " + gains + " --log " + gains,
                {"--log: " + gains + " is also the gains file being simulated (an input)"});
  EXPECT_EQ(Read(model), model_before);
  EXPECT_EQ(Read(box), box_before);
  EXPECT_EQ(Read(gains), gains_before);
}

// The pipeline writes DIR/box.json: a --box given there would be overwritten by identify's.
TEST(OutputsApart, ThePipelineRefusesAnInputAmongItsOutputFiles) {
  const fs::path dir = TempDir();
  fs::create_directory(dir / "out");
  const std::string box = Copy("box_table1.json", dir / "out", "box.json");
  const std::string before = Read(box);
  ExpectRefused(kPneumo + " pipeline " + kData + "/logs/tracking_17kg.csv --initial " + kData +
                    "/nominal_model.json --box " + box + " -o " + (dir / "out").string(),
                {"--output: " + box + " is also the --box file (an input)"});
  EXPECT_EQ(Read(box), before);
}

}  // namespace

namespace {

const std::string kRigCli = PNEUMO_BINARY_DIR "/apps/pneumo-rig";

TEST(OutputsApart, TheRigsRecordAndFlowRefuseToWriteOverTheirRigFile) {
  const fs::path dir = TempDir();
  const std::string rig = (dir / "rig.json").string();
  ASSERT_EQ(RunCommand(kRigCli + " defaults -o " + rig).exit_code, 0);
  const std::string before = Read(rig);
  fs::create_hard_link(rig, dir / "link.json");
  ExpectRefused(kRigCli + " record --rig " + rig + " --duration 1 -o " + rig,
                {"-o: " + rig + " is also the --rig file (an input): refusing to overwrite it"});
  ExpectRefused(kRigCli + " flow --rig " + rig + " -o " + (dir / "link.json").string(),
                {"link.json is also the --rig file (an input)"});
  EXPECT_EQ(Read(rig), before);
}

}  // namespace
