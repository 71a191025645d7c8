// Hostile inputs against the three programs as a user (or an adversary) runs them: options out
// of range, absurd files, outputs that cannot be written, signals in the middle of a write.
// Each case is refused before any work with a message naming the file, the field or the flag,
// and a failing command leaves every output as it was (issue 11, "Parsers and arguments").
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pneumo/model/atomic_file.hpp"
#include "support/run_command.hpp"
#include "support/test_dir.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using pneumo::test::Output;
using pneumo::test::RunCommand;
namespace fs = std::filesystem;

const std::string kPneumo = PNEUMO_BINARY_DIR "/apps/pneumo";
const std::string kRig = PNEUMO_BINARY_DIR "/apps/pneumo-rig";
const std::string kRun = PNEUMO_BINARY_DIR "/apps/pneumo-run";
const std::string kData = PNEUMO_SOURCE_DIR "/data";

fs::path TempDir() { return pneumo::test::FreshTestDir("pneumo_hostile_cli"); }

std::string Write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

std::string Read(const fs::path& path) { return pneumo::model::ReadWholeFile(path.string()); }

int TemporaryFiles(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

void ExpectRefused(const std::string& command, const std::vector<std::string>& parts) {
  const Output r = RunCommand(command);
  EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.out;
  for (const std::string& p : parts) EXPECT_THAT(r.out, HasSubstr(p)) << command;
  // One line of ours, never a library's.
  EXPECT_THAT(r.out, Not(HasSubstr("json.exception"))) << command;
  EXPECT_THAT(r.out, Not(HasSubstr("std::bad_alloc"))) << command;
  EXPECT_THAT(r.out, Not(HasSubstr("max_size"))) << command;
  EXPECT_THAT(r.out, Not(HasSubstr("ParameterBlock"))) << command;
  EXPECT_THAT(r.out, Not(HasSubstr("InitGoogleLogging"))) << command;
}

// The options of pneumo-rig and pneumo-run get the same refusal as pneumo's.
TEST(HostileOptions, RigAndRunRefuseNonFiniteNegativeAndAbsurdValuesNamingTheFlag) {
  const std::string gains = kData + "/gains_hand_tuned.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {kRig + " record --duration nan -o x.csv", "--duration: must be a finite number"},
      {kRig + " record --duration 1e300 -o x.csv", "--duration: must be in [0, 86400]"},
      {kRig + " record --mass nan -o x.csv", "--mass: must be a finite number"},
      {kRig + " record --mass -3 -o x.csv", "--mass: must be > 0"},
      {kRig + " record --kp inf -o x.csv", "--kp: must be a finite number"},
      {kRig + " record --prbs-amplitude nan -o x.csv", "--prbs-amplitude: must be a finite number"},
      {kRig + " record --seed -1 -o x.csv", "--seed: must not be negative"},
      {kRig + " flow --seed -1 -o x.csv", "--seed: must not be negative"},
      {kRig + " serve --duration nan", "--duration: must be a finite number"},
      {kRig + " serve --drop-fraction nan", "--drop-fraction: must be a finite number"},
      {kRig + " serve --delay-ms inf", "--delay-ms: must be a finite number"},
      {kRig + " serve --initial-position nan", "--initial-position: must be a finite number"},
      {kRig + " serve --nan-after -5", "--nan-after: must not be negative"},
      {kRig + " serve --seed -1", "--seed: must not be negative"},
      {kRun + " " + gains + " --bench sim --seed -1", "--seed: must not be negative"},
      {kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " + kData +
           "/nominal_model.json --segment-length 1e-300 -o x.json",
       "--segment-length: must be in [0.01, 100]"},
      {kPneumo + " simulate " + gains + " --mass 1e300", "--mass: must be in"},
      {kPneumo + " synthesize " + kData + "/nominal_model.json --sample-time 1e-9 -o x.json",
       "--sample-time: must be in"},
  };
  for (const auto& [command, message] : cases) ExpectRefused(command, {message});
}

TEST(HostileOptions, TheRigRefusesAStartOutsideItsEndStops) {
  ExpectRefused(kRig + " serve --initial-position 0.3 --port 0",
                {"--initial-position", "outside the rig's end stops"});
}

// Absurd files at every command, refused at the reader with the file and the field or line.
TEST(HostileFiles, AbsurdValuesAreRefusedAtTheReaderNamingFileAndField) {
  const fs::path dir = TempDir();
  nlohmann::json gains = nlohmann::json::parse(Read(kData + "/gains_hand_tuned.json"));
  gains["model"]["flow"]["P"]["psi_pos_kg_per_s_V"] = {-1e-3};
  const std::string negative_psi = Write(dir / "negative_psi.json", gains.dump());
  ExpectRefused(kPneumo + " simulate " + negative_psi,
                {negative_psi + ": /model/flow/P/psi_pos_kg_per_s_V: psi must be positive"});
  ExpectRefused(kPneumo + " check-gains " + negative_psi, {"/model/flow/P/psi_pos_kg_per_s_V"});

  std::string text = Read(kData + "/gains_hand_tuned.json");
  text.replace(text.find("\"alpha_m\""), 9, "\"alpha_m\": 1e400, \"unused\"");
  const std::string overflow = Write(dir / "overflow.json", text);
  ExpectRefused(kPneumo + " simulate " + overflow, {overflow + ":", "1e400 is out of the range of a double"});

  nlohmann::json spec = nlohmann::json::parse(Read(kData + "/spec_default.json"));
  spec["verdict"]["max_failed_runs"] = 1e300;
  const std::string bad_spec = Write(dir / "spec.json", spec.dump());
  ExpectRefused(kPneumo + " validate " + kData + "/gains_hand_tuned.json --no-write --spec " + bad_spec,
                {bad_spec + ": /verdict/max_failed_runs: expected a count in [0, 10000000]"});

  const std::string outside = Write(dir / "outside.json", R"({"schema": "pneumo.trajectory/1",
    "initial_position_m": 0.0, "segments": [{"hold_s": 0.5}, {"move_to_m": 0.4, "duration_s": 1.0}]})");
  ExpectRefused(kPneumo + " simulate " + kData + "/gains_hand_tuned.json --trajectory " + outside,
                {outside + ": /segments/1/move_to_m: 0.4 m is outside the stroke"});
  ExpectRefused(kPneumo + " synthesize " + kData + "/nominal_model.json --trajectory " + outside +
                    " -o " + (dir / "g.json").string(),
                {outside + ": /segments/1/move_to_m"});
  const std::string forever = Write(dir / "forever.json", R"({"schema": "pneumo.trajectory/1",
    "initial_position_m": 0.0, "segments": [{"hold_s": 1e300}]})");
  ExpectRefused(kPneumo + " simulate " + kData + "/gains_hand_tuned.json --trajectory " + forever,
                {forever + ": /segments/0/hold_s: must be in [0.001, 3600]"});
  EXPECT_FALSE(fs::exists(dir / "g.json"));
}

// A log that reaches the solver with absurd values made Ceres fail deep inside; now the reader
// (and identify, against the initial model's stroke) names the file, the line and the column.
TEST(HostileFiles, AbsurdLogsAreRefusedBeforeTheFit) {
  const fs::path dir = TempDir();
  const std::string good = Read(kData + "/logs/tracking_17kg.csv");
  // The first data row: the line after the header.
  const auto header = good.find("t[s]");
  const auto row = good.find('\n', header) + 1;
  const int row_line = 1 + static_cast<int>(std::count(good.begin(), good.begin() + row, '\n'));
  const auto replace_first_row = [&](const std::string& name, const std::string& new_row) {
    std::string text = good;
    text.replace(row, text.find('\n', row) - row, new_row);
    return Write(dir / name, text);
  };
  // Column order of the sample logs: t,u,p_P,p_N,y,...
  std::string first = good.substr(row, good.find('\n', row) - row);
  std::vector<std::string> fields;
  for (std::size_t b = 0, e; b <= first.size(); b = e + 1) {
    e = first.find(',', b);
    if (e == std::string::npos) e = first.size();
    fields.push_back(first.substr(b, e - b));
  }
  const auto with = [&](std::size_t i, const std::string& v) {
    std::vector<std::string> f = fields;
    f[i] = v;
    std::string out;
    for (std::size_t k = 0; k < f.size(); ++k) out += (k ? "," : "") + f[k];
    return out;
  };
  const std::string model = dir.string() + "/m.json";
  const std::string huge = replace_first_row("huge.csv", with(2, "1e308"));
  ExpectRefused(kPneumo + " identify " + huge + " --initial " + kData + "/nominal_model.json -o " + model,
                {huge + ":" + std::to_string(row_line) + ": column 'p_P'", "out of range"});
  const std::string far = replace_first_row("far.csv", with(4, "5"));
  ExpectRefused(kPneumo + " identify " + far + " --initial " + kData + "/nominal_model.json -o " + model,
                {far + ":" + std::to_string(row_line) + ": column 'y': 5 m is outside the stroke"});
  std::string negative_mass = good;
  negative_mass.replace(negative_mass.find("# mass_kg: "), 11, "# mass_kg: -");
  const std::string prior = Write(dir / "prior.csv", negative_mass);
  ExpectRefused(kPneumo + " identify " + prior + " --initial " + kData + "/nominal_model.json -o " + model,
                {prior + ":", "metadata key 'mass_kg': must be in (0, 10000]"});
  EXPECT_FALSE(fs::exists(model));
}

// A log that passes every check but makes Ceres' residuals fail to evaluate now and then (a
// pressure spike to 10 bar every 7 samples): Ceres warns through glog, which pneumo initializes
// quietly, so neither "Logging before InitGoogleLogging()" nor the warning reaches the user.
TEST(HostileFiles, TheSolverIsQuietOnStderr) {
  const fs::path dir = TempDir();
  std::string text = Read(kData + "/logs/tracking_17kg.csv");
  std::size_t at = text.find('\n', text.find("t[s]")) + 1;
  for (int row = 0; at < text.size(); ++row) {
    const std::size_t end = text.find('\n', at);
    if (row % 7 == 0) {
      const std::size_t a = text.find(',', at) + 1, b = text.find(',', a) + 1, c = text.find(',', b);
      text.replace(b, c - b, "1.0e6");
    }
    at = text.find('\n', at);
    if (at == std::string::npos) break;
    ++at;
    (void)end;
  }
  const std::string log = Write(dir / "spiky.csv", text);
  const Output r = RunCommand(kPneumo + " identify " + log + " --initial " + kData +
                              "/nominal_model.json -o " + (dir / "m.json").string());
  EXPECT_THAT(r.out, Not(HasSubstr("InitGoogleLogging")));
  EXPECT_THAT(r.out, Not(HasSubstr("residual_block")));
}

// identify checks --box-out and --plot before the fit, so model.json stays as it was.
TEST(HostileOutputs, IdentifyLeavesTheModelAsItWasWhenAnotherOutputCannotBeWritten) {
  const fs::path dir = TempDir();
  const std::string model = Write(dir / "model.json", "the old model\n");
  const std::string args = kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " +
                           kData + "/nominal_model.json -o " + model;
  ExpectRefused(args + " --box-out " + (dir / "missing" / "box.json").string(),
                {"--box-out: cannot write", "missing"});
  const std::string file = Write(dir / "plots", "a file\n");
  ExpectRefused(args + " --plot " + file, {"--plot: cannot write into", "is not a directory"});
  EXPECT_EQ(Read(model), "the old model\n");
  EXPECT_EQ(TemporaryFiles(dir), 0);
}

// validate checks --junit and --report before the runs, so the gains file keeps its block.
TEST(HostileOutputs, ValidateLeavesTheGainsFileAsItWasWhenAReportCannotBeWritten) {
  const fs::path dir = TempDir();
  const std::string original = Read(kData + "/gains_hand_tuned.json");
  const std::string gains = Write(dir / "gains.json", original);
  ExpectRefused(kPneumo + " validate " + gains + " --runs 0 --junit " + (dir / "missing" / "j.xml").string(),
                {"--junit: cannot write"});
  const std::string file = Write(dir / "report", "a file\n");
  ExpectRefused(kPneumo + " validate " + gains + " --runs 0 --report " + file,
                {"--report: cannot write into", "is not a directory"});
  EXPECT_EQ(Read(gains), original);
}

// The pipeline reads every input and checks its output folder before identification.
TEST(HostileOutputs, ThePipelineRefusesBadInputsBeforeWritingAnything) {
  const fs::path dir = TempDir();
  const std::string outside = Write(dir / "outside.json", R"({"schema": "pneumo.trajectory/1",
    "initial_position_m": -0.3, "segments": [{"hold_s": 0.5}]})");
  const std::string out = (dir / "out").string();
  const std::string args = kPneumo + " pipeline " + kData + "/logs/tracking_17kg.csv --initial " +
                           kData + "/nominal_model.json";
  ExpectRefused(args + " --trajectory " + outside + " -o " + out,
                {outside + ": /initial_position_m: -0.3 m is outside the stroke"});
  EXPECT_FALSE(fs::exists(out));
  const std::string file = Write(dir / "file", "a file\n");
  ExpectRefused(args + " -o " + file, {"--output: cannot write into", "is not a directory"});
  EXPECT_EQ(Read(file), "a file\n");
}

// A real signal to a child process while an output is being written (the test hook holds each
// atomic write between its temporary file and the rename): no *.tmp.* is left, the target keeps
// its old contents, and the process dies of the signal.
struct Killed {
  bool by_signal;
  int temporaries_before;
};

Killed KillDuringAWrite(const std::string& command, const fs::path& watched, int signal_number) {
  const pid_t child = ::fork();
  if (child == 0) {
    ::setenv("PNEUMO_TEST_WRITE_PAUSE_MS", "30000", 1);
    ::execl("/bin/sh", "sh", "-c", ("exec " + command + " >/dev/null 2>&1").c_str(), nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int before = 0;
  while ((before = TemporaryFiles(watched)) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(child, signal_number);
  int status = 0;
  ::waitpid(child, &status, 0);
  return {WIFSIGNALED(status) && WTERMSIG(status) == signal_number, before};
}

TEST(HostileSignals, AKillDuringAWriteLeavesNoTemporaryFile) {
  const fs::path dir = TempDir();
  const std::string out = Write(dir / "rig.json", "old\n");
  const Killed k = KillDuringAWrite(kRig + " defaults -o " + out, dir, SIGTERM);
  EXPECT_EQ(k.temporaries_before, 1);
  EXPECT_TRUE(k.by_signal);
  EXPECT_EQ(TemporaryFiles(dir), 0);
  EXPECT_EQ(Read(out), "old\n");
}

TEST(HostileSignals, ACtrlCDuringTheReportLeavesNoTemporaryFileAndTheGainsAsTheyWere) {
  const fs::path dir = TempDir();
  const std::string original = Read(kData + "/gains_hand_tuned.json");
  const std::string gains = Write(dir / "gains.json", original);
  const fs::path report = dir / "report";
  const Killed k = KillDuringAWrite(kPneumo + " validate " + gains + " --runs 0 --report " + report.string() +
                                        " --junit " + (dir / "j.xml").string(),
                                    dir, SIGINT);
  EXPECT_EQ(k.temporaries_before, 1);
  EXPECT_TRUE(k.by_signal);
  EXPECT_EQ(TemporaryFiles(dir), 0);
  EXPECT_EQ(Read(gains), original);
  EXPECT_FALSE(fs::exists(dir / "j.xml"));
}

}  // namespace
