// mpirun -n 2 pneumo validate|tune: the runs shared between two ranks give the files one process
// writes, byte for byte (ctest label `mpi`; OpenMPI on localhost, oversubscribed).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_command.hpp"
#include "support/test_dir.hpp"

namespace {

using ::testing::HasSubstr;
using pneumo::test::Output;
using pneumo::test::RunCommand;
namespace fs = std::filesystem;

const std::string kPneumo = PNEUMO_BINARY_DIR "/apps/pneumo";
const std::string kData = PNEUMO_SOURCE_DIR "/data";
// CI runs as root, which OpenMPI refuses unless told; --oversubscribe: 2 ranks on any machine.
const std::string kMpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " PNEUMO_MPIEXEC
                            " -n 2 --oversubscribe ";

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Output RunIn(const fs::path& dir, const std::string& command) { return RunCommand("cd " + dir.string() + " && " + command); }

TEST(Mpirun, TwoRanksValidateAsOneProcessWithTheirThreads) {
  const fs::path dir = pneumo::test::FreshTestDir("mpirun");
  fs::create_directories(dir / "one");
  fs::create_directories(dir / "two");
  fs::copy_file(kData + "/gains_hand_tuned.json", dir / "one" / "gains.json");
  fs::copy_file(kData + "/gains_hand_tuned.json", dir / "two" / "gains.json");
  // 2 threads in one process, 1 thread in each of 2 ranks: the block records 2 either way.
  const Output one = RunIn(dir / "one", kPneumo + " validate gains.json --runs 60 --threads 2 --junit junit.xml");
  ASSERT_EQ(one.exit_code, 1) << one.out;  // the hand-tuned gains fail Table I's box
  const Output two = RunIn(dir / "two", kMpirun + kPneumo + " validate gains.json --runs 60 --threads 1 --junit junit.xml");
  ASSERT_EQ(two.exit_code, 1) << two.out;
  EXPECT_TRUE(Slurp(dir / "two" / "gains.json") == Slurp(dir / "one" / "gains.json")) << "the gains files differ";
  // Rank 0 alone prints.
  std::size_t verdicts = 0;
  for (std::size_t at = two.out.find("verdict: "); at != std::string::npos; at = two.out.find("verdict: ", at + 1))
    ++verdicts;
  EXPECT_EQ(verdicts, 1u) << two.out;
  // A shard run by two ranks is that shard.
  ASSERT_EQ(RunIn(dir / "one", kPneumo + " validate gains.json --runs 60 --threads 2 --shard 1/2 -o part.json").exit_code, 0);
  ASSERT_EQ(RunIn(dir / "two", kMpirun + kPneumo + " validate gains.json --runs 60 --threads 1 --shard 1/2 -o part.json").exit_code, 0);
  std::string a = Slurp(dir / "one" / "part.json"), b = Slurp(dir / "two" / "part.json");
  const auto without_time = [](std::string s) { return s.erase(s.find("\"wall_time_s\":"), s.find(",", s.find("\"wall_time_s\":")) - s.find("\"wall_time_s\":")); };
  EXPECT_TRUE(without_time(b) == without_time(a)) << "the parts differ (beyond their wall time)";
}

TEST(Mpirun, TwoRanksTuneAsOneProcess) {
  const fs::path dir = pneumo::test::FreshTestDir("mpirun");
  const std::string args = " tune " + kData + "/identified_model.json --box " + kData +
                           "/identified_box.json --budget 400 --runs 10 -o gains.json";
  fs::create_directories(dir / "one");
  fs::create_directories(dir / "two");
  const Output one = RunIn(dir / "one", kPneumo + args + " --threads 2");
  const Output two = RunIn(dir / "two", kMpirun + kPneumo + args + " --threads 1");
  ASSERT_TRUE(fs::exists(dir / "one" / "gains.json")) << one.out;
  EXPECT_EQ(two.exit_code == 0, one.exit_code == 0) << two.out;
  EXPECT_THAT(one.out, HasSubstr("tuned: alpha_m"));
  EXPECT_TRUE(Slurp(dir / "two" / "gains.json") == Slurp(dir / "one" / "gains.json")) << "the gains files differ";
}

TEST(Mpirun, CommandsThatDoNotShareTheirRunsAreRefused) {
  const fs::path dir = pneumo::test::FreshTestDir("mpirun");
  const Output r = RunIn(dir, kMpirun + kPneumo + " simulate " + kData + "/gains_hand_tuned.json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("pneumo simulate runs on one process: under mpirun (2 ranks) only validate and tune"));
}

}  // namespace
