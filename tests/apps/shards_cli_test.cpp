// pneumo validate --shard / --merge as a user runs them: three shards merged give the gains
// file, JUnit file and report one process writes, byte for byte (less the wall times and the
// command line); bad merges are one line naming the part and what is wrong.
#include <filesystem>
#include <fstream>
#include <algorithm>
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
const std::string kGains = PNEUMO_SOURCE_DIR "/data/gains_hand_tuned.json";

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What differs between two runs of the same validation: how long it took, how it was typed.
// (String search, not <regex>: GCC 12's <regex> trips -Wmaybe-uninitialized under ASan.)
std::string WithoutTimes(const std::string& text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t eol = std::min(text.find('\n', i), text.size());
    std::string line = text.substr(i, eol - i);
    i = eol + 1;
    if (line.rfind("| command |", 0) == 0 || line.rfind("| threads, wall time |", 0) == 0) continue;
    for (std::size_t at; (at = line.find(" time=\"")) != std::string::npos;) {
      const std::size_t close = line.find('"', at + 7);
      line.erase(at, (close == std::string::npos ? line.size() : close + 1) - at);
    }
    out += line;
    if (eol < text.size()) out += '\n';
  }
  return out;
}

// `pneumo ARGS` run in `dir` (so that the paths it prints are the same for both runs).
Output RunIn(const fs::path& dir, const std::string& args) {
  return RunCommand("cd " + dir.string() + " && " + kPneumo + " " + args);
}

TEST(ShardsCommand, ThreeShardsMergedWriteWhatOneProcessWritesByteForByte) {
  const fs::path dir = pneumo::test::FreshTestDir("shards_cli");
  const fs::path one = dir / "one", merged = dir / "merged";
  fs::create_directories(one);
  fs::create_directories(merged);
  fs::copy_file(kGains, one / "gains.json");
  fs::copy_file(kGains, merged / "gains.json");
  const Output single = RunIn(one, "validate gains.json --runs 40 --threads 3 --junit junit.xml --report report");
  ASSERT_EQ(single.exit_code, 1) << single.out;  // the hand-tuned gains fail Table I's box
  for (int k = 0; k < 3; ++k) {
    const std::string K = std::to_string(k);
    const Output shard = RunIn(merged, "validate gains.json --runs 40 --threads 1 --shard " + K + "/3 -o part" + K + ".json");
    ASSERT_EQ(shard.exit_code, 0) << shard.out;
    EXPECT_THAT(shard.out, HasSubstr(k == 0 ? "57 of 169 runs" : "56 of 169 runs"));  // 1 + 128 + 40
  }
  // The shards left the gains file as it was; the merge takes the parts in any order.
  EXPECT_EQ(Slurp(merged / "gains.json"), Slurp(kGains));
  const Output merge = RunIn(merged, "validate gains.json --merge part2.json part0.json part1.json --junit junit.xml "
                                     "--report report");
  ASSERT_EQ(merge.exit_code, 1) << merge.out;
  EXPECT_THAT(merge.out, HasSubstr("merged 3 parts"));
  EXPECT_EQ(Slurp(merged / "gains.json"), Slurp(one / "gains.json"));  // the whole file, validation block and all
  EXPECT_NE(Slurp(one / "gains.json"), Slurp(kGains));
  EXPECT_EQ(WithoutTimes(Slurp(merged / "junit.xml")), WithoutTimes(Slurp(one / "junit.xml")));
  EXPECT_NE(Slurp(one / "junit.xml").find(" time="), std::string::npos);
  for (const char* data : {"runs.dat", "envelope.dat", "nominal.dat", "worst.dat", "hist_max_error.dat",
                           "hist_chattering.dat", "plots.gp"})
    EXPECT_EQ(Slurp(merged / "report" / data), Slurp(one / "report" / data)) << data;
  const std::string report = Slurp(one / "report" / "report.md");
  EXPECT_NE(report.find("| threads, wall time |"), std::string::npos);
  EXPECT_EQ(WithoutTimes(Slurp(merged / "report" / "report.md")), WithoutTimes(report));
  // The printed summary too, but for the first line (its time) and the files' names.
  const auto summary = [](const std::string& out) {
    const std::size_t from = out.find("\nbox: "), to = out.find("\nwrote");
    return out.substr(from, to - from);
  };
  EXPECT_EQ(summary(merge.out), summary(single.out));
}

TEST(ShardsCommand, BadMergesAreOneLineNamingThePart) {
  const fs::path dir = pneumo::test::FreshTestDir("shards_cli");
  const std::string d = dir.string() + "/";
  fs::copy_file(kGains, dir / "gains.json");
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(RunCommand(kPneumo + " validate " + d + "gains.json --runs 4 --threads 1 --shard " + std::to_string(k) +
                         "/3 -o " + d + "p" + std::to_string(k) + ".json").exit_code, 0);
  ASSERT_EQ(RunCommand(kPneumo + " validate " + d + "gains.json --runs 4 --seed 2 --threads 1 --shard 1/3 -o " + d +
                       "seed2.json").exit_code, 0);
  const auto merge = [&](const std::string& parts, const std::string& gains = "gains.json") {
    return RunCommand(kPneumo + " validate " + d + gains + " --merge " + parts);
  };
  Output r = merge(d + "p0.json " + d + "p2.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("pneumo: --merge: 1 of 3 shards missing: 1/3"));
  r = merge(d + "p0.json " + d + "p1.json " + d + "p1.json " + d + "p2.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("p1.json: /shard: shard 1/3 twice"));
  r = merge(d + "p0.json " + d + "seed2.json " + d + "p2.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("seed2.json: /setup/seed: 2 differs from"));
  // Another gains file: the parts' binding names the gains they ran.
  std::string edited = Slurp(kGains);
  edited.replace(edited.find("\"alpha_m\": 20"), 13, "\"alpha_m\": 21");
  std::ofstream(dir / "edited.json") << edited;
  r = merge(d + "p0.json " + d + "p1.json " + d + "p2.json", "edited.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("p0.json: /setup/binds: the parts ran other gains than"));
  // What the parts ran is theirs to say; the shard's outputs are the merge's.
  r = RunCommand(kPneumo + " validate " + d + "gains.json --seed 3 --merge " + d + "p0.json " + d + "p1.json " + d +
                 "p2.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("--seed: not with --merge: the parts say what was run"));
  r = RunCommand(kPneumo + " validate " + d + "gains.json --shard 0/3 -o " + d + "x.json --report " + d + "rep");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("--report: not with --shard"));
  r = RunCommand(kPneumo + " validate " + d + "gains.json --shard 3/3 -o " + d + "x.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("--shard: expected K/N with 0 <= K < N"));
  EXPECT_FALSE(fs::exists(dir / "x.json"));
  EXPECT_EQ(Slurp(dir / "gains.json"), Slurp(kGains));  // no merge wrote anything
}

}  // namespace
