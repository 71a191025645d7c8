// End to end on loopback: `pneumo-rig serve` (the virtual rig, real time, clock master) and
// `pneumo-run`, as a user runs them, with the fault injection of the serve command.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/json_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/signature.hpp"
#include "runtime/runtime_test_support.hpp"
#include "support/run_command.hpp"

namespace {

using ::testing::HasSubstr;

const std::string kRun = PNEUMO_BINARY_DIR "/apps/pneumo-run";
const std::string kRig = PNEUMO_BINARY_DIR "/apps/pneumo-rig";

using pneumo::test::Output;
using pneumo::test::ReadAll;
using pneumo::test::RunCommand;

// A `pneumo-rig serve` on an ephemeral port, for one session.
class Server {
 public:
  explicit Server(const std::string& flags) {
    pipe_ = popen((kRig + " serve --port 0 --connect-timeout 10 --rt " + flags + " 2>&1").c_str(),
                  "r");
    std::array<char, 512> line{};
    if (pipe_ && std::fgets(line.data(), line.size(), pipe_)) first_line_ = line.data();
    const auto at = first_line_.find("127.0.0.1:");
    if (at != std::string::npos) port_ = std::stoi(first_line_.substr(at + 10));
  }
  ~Server() { (void)Finish(); }
  std::string url() const { return "udp://127.0.0.1:" + std::to_string(port_); }
  int port() const { return port_; }
  // Waits for the session to end; the server's output after its first line.
  std::string Finish() {
    if (!pipe_) return rest_;
    rest_ = ReadAll(pipe_);
    pclose(pipe_);
    pipe_ = nullptr;
    return rest_;
  }

 private:
  FILE* pipe_{};
  std::string first_line_, rest_;
  int port_{0};
};

// data/gains_smooth.json when it exists (hand-tuned), else the same kind of gains built here.
std::string WorkingGains(const std::filesystem::path& dir) {
  const std::string shipped = PNEUMO_SOURCE_DIR "/data/gains_smooth.json";
  if (std::filesystem::exists(shipped)) return shipped;
  const std::string path = (dir / "gains.json").string();
  pneumo::model::WriteGains(path, pneumo::test::HandTunedGains());
  return path;
}

std::string Metadata(const pneumo::model::RigLog& log, const std::string& key) {
  for (const auto& [k, v] : log.metadata)
    if (k == key) return v;
  return "";
}

struct Session {
  Output run;
  std::string server;
  pneumo::model::RigLog log;
};

Session RunAgainstServer(const std::string& serve_flags, const std::string& run_flags = "") {
  const auto dir = pneumo::test::TestDir();
  const std::string log = (dir / "run.csv").string();
  Server server(serve_flags);
  EXPECT_GT(server.port(), 0) << "the server did not print its port";
  Session s;
  s.run = RunCommand(kRun + " " + WorkingGains(dir) + " --allow-unverified --rt --bench " +
              server.url() + " --log " + log + " " + run_flags);
  s.server = server.Finish();
  if (std::filesystem::exists(log)) s.log = pneumo::model::ReadLog(log);  // throws if broken
  return s;
}

// Smoke test of a session over loopback in real time. The host may miss deadlines (2 cores, a
// compiler beside it), so a safety stop is an allowed end; what must hold either way is that the
// bench was stopped by the controller and the log is whole. The faults' exact outcomes are
// tested deterministically in-process (controller_test, link_safety_test, bench_server_test).
TEST(EndToEnd, ASessionOverUdpEndsWithTheBenchStoppedByTheController) {
  const Session s = RunAgainstServer("--initial-position -0.125 --seed 3");
  ASSERT_TRUE(s.run.exit_code == 0 || s.run.exit_code == 3) << s.run.out;
  EXPECT_THAT(s.run.out, HasSubstr("period jitter p50"));
  EXPECT_THAT(s.run.out, HasSubstr("command lag (seq - 1 - applied_seq): p50 "));
  EXPECT_THAT(s.server, HasSubstr("stopped by the controller"));
  ASSERT_GT(s.log.size(), 0u);
  EXPECT_EQ(s.log.y_ref_m.size(), s.log.size());
  EXPECT_EQ(Metadata(s.log, "unverified"), "true");
  if (s.run.exit_code == 0) {
    EXPECT_EQ(s.log.u_V.back(), 0.0) << "the last command puts the valves to null";
    EXPECT_THAT(s.run.out, HasSubstr("completed at t = 4.560 s"));
    EXPECT_NEAR(s.log.t_s.back(), 4.56, 1e-9);
    double max_error = 0.0;
    for (std::size_t k = 0; k < s.log.size(); ++k)
      max_error = std::max(max_error, std::abs(s.log.y_m[k] - s.log.y_ref_m[k]));
    EXPECT_LT(max_error, 3e-3) << s.run.out;
  }
}

// Supervisor spec: more than 5 of the last 50 samples lost (or 3 in a row, or the bench's
// watchdog) is a safety stop, not a ride-through. With 20 % lost each way it always trips; which
// limit trips first depends on the draws and the host.
TEST(EndToEnd, TwentyPercentLossEndsInASafeStopWithTheLogIntact) {
  const Session s = RunAgainstServer("--initial-position -0.125 --drop-fraction 0.2 --seed 5");
  EXPECT_EQ(s.run.exit_code, 3) << s.run.out;
  EXPECT_THAT(s.run.out, HasSubstr("safety stop at t = "));
  // Each copy of the stop is lost with p = 0.2, and every measurement after it is answered by
  // three more for 25 periods: the bench misses them all with p ~ 1e-17.
  EXPECT_THAT(s.server, HasSubstr("stopped by the controller")) << s.server;
  ASSERT_GT(s.log.size(), 0u);
  EXPECT_THAT(Metadata(s.log, "stop"), HasSubstr("safety stop"));
}

TEST(EndToEnd, RefusesGainsForAnotherSampleTime) {
  const auto dir = pneumo::test::TestDir();
  pneumo::model::Gains g = pneumo::test::HandTunedGains();
  g.controller.sample_time_s = 0.005;
  const std::string path = (dir / "gains_5ms.json").string();
  pneumo::model::WriteGains(path, g);
  Server server("");
  const Output r = RunCommand(kRun + " " + path + " --allow-unverified --bench " + server.url());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("gains_5ms.json: /controller/sample_time_s: 0.005 s, but the "
                               "bench samples every 0.004 s"));
  EXPECT_THAT(server.Finish(), HasSubstr("stopped by the controller"));
}


TEST(EndToEnd, RefusesAnotherSchema) {
  const auto dir = pneumo::test::TestDir();
  const std::string path = (dir / "old.json").string();
  std::ofstream(path) << R"({"schema": "pneumo.gains/0"})";
  const Output r = RunCommand(kRun + " " + path + " --bench sim");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("old.json"));
  EXPECT_THAT(r.out, HasSubstr("/schema"));
}

// A socket where a bench would be: what pneumo-run sent to it, once pneumo-run has exited.
class Listener {
 public:
  Listener() {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    socklen_t length = sizeof addr;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &length);
    port_ = ntohs(addr.sin_port);
  }
  ~Listener() { close(fd_); }
  std::string url() const { return "udp://127.0.0.1:" + std::to_string(port_); }
  bool ReceivedAnything() {
    std::array<char, 64> buffer{};
    return recv(fd_, buffer.data(), buffer.size(), 0) >= 0;
  }

 private:
  int fd_{-1};
  int port_{};
};

TEST(EndToEnd, ALogIntoAMissingDirectoryIsRefusedBeforeAnyCommand) {
  const auto dir = pneumo::test::TestDir();
  const std::string log = (dir / "missing" / "run.csv").string();
  Listener bench;
  const Output r = RunCommand(kRun + " " + WorkingGains(dir) + " --allow-unverified --bench " +
                              bench.url() + " --log " + log);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--log: cannot write '" + log + "'"));
  EXPECT_FALSE(bench.ReceivedAnything()) << "not even a hello";
}

TEST(EndToEnd, RefusesGainsWithoutACertificateBeforeAnyCommand) {
  const auto dir = pneumo::test::TestDir();
  const std::string path = (dir / "hand.json").string();
  pneumo::model::WriteGains(path, pneumo::test::HandTunedGains());
  Listener bench;
  const Output r = RunCommand(kRun + " " + path + " --bench " + bench.url());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("hand.json: /certificate: missing"));
  EXPECT_THAT(r.out, HasSubstr("--allow-unverified"));
  EXPECT_FALSE(bench.ReceivedAnything()) << "not even a hello";
}

TEST(EndToEnd, RefusesTheForgedMinimalFileBeforeAnyCommand) {
  const auto dir = pneumo::test::TestDir();
  const std::string path = (dir / "forged.json").string();
  nlohmann::json j = pneumo::model::ToJson(pneumo::test::HandTunedGains());
  j["certificate"] = {{"holds", true}};
  j["validation"] = {{"passed", true}};
  std::ofstream(path) << j.dump();
  Listener bench;
  const Output r = RunCommand(kRun + " " + path + " --bench " + bench.url());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("forged.json: /certificate/method: missing required string"));
  EXPECT_FALSE(bench.ReceivedAnything()) << "not even a hello";
}

TEST(EndToEnd, RefusesGainsEditedAfterValidation) {
  const auto dir = pneumo::test::TestDir();
  const std::string path = (dir / "edited.json").string();
  pneumo::model::Gains g = pneumo::test::CertifiedGains();
  g.controller.alpha_m = 25.0;
  pneumo::model::WriteGains(path, g);
  Listener bench;
  const Output r = RunCommand(kRun + " " + path + " --bench " + bench.url());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("edited.json: /certificate/binds: alpha_m was edited after certification "
                               "(the block was computed for 20, the file has 25)"));
  EXPECT_FALSE(bench.ReceivedAnything()) << "not even a hello";
}

TEST(EndToEnd, RequireSignatureRunsOnlyGainsThatKeySigned) {
  namespace m = pneumo::model;
  const auto dir = pneumo::test::TestDir();
  const std::string ci = (dir / "ci").string(), other = (dir / "other").string();
  (void)m::WriteNewKeyPair(ci);
  (void)m::WriteNewKeyPair(other);
  const std::string ci_id = m::ReadPublicKey(ci + ".pub").key_id;
  const nlohmann::json unsigned_gains = m::ToJson(pneumo::test::CertifiedGains());
  const auto write = [&](const std::string& name, const nlohmann::json& j) {
    const std::string path = (dir / name).string();
    m::WriteJsonFile(path, j);
    return path;
  };
  nlohmann::json by_ci = unsigned_gains, by_other = unsigned_gains;
  by_ci["signature"] = m::SignatureBlock(by_ci, m::ReadSecretKey(ci + ".key"));
  by_other["signature"] = m::SignatureBlock(by_other, m::ReadSecretKey(other + ".key"));
  nlohmann::json edited = by_ci;
  edited["controller"]["lambda_per_s"] = 31.0;
  const std::string flag = " --require-signature " + ci + ".pub --bench ";

  struct Refused {
    std::string file, message;
  };
  for (const Refused& c : {Refused{write("unsigned.json", unsigned_gains), "not signed (no /signature block)"},
                           Refused{write("other.json", by_other), "signed by key "},
                           Refused{write("edited.json", edited), "the signature by key " + ci_id + " does not match the file: it was edited after signing"}}) {
    Listener bench;
    const Output r = RunCommand(kRun + " " + c.file + " --allow-unverified" + flag + bench.url());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.file + ": " + c.message)) << r.out;
    EXPECT_THAT(r.out, HasSubstr("(nothing was sent to the bench)"));
    EXPECT_FALSE(bench.ReceivedAnything()) << c.file << ": not even a hello";
  }
  const std::string good = write("signed.json", by_ci);
  const Output r = RunCommand(kRun + " " + good + flag + "sim");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("pneumo-run: " + good + ": good signature by key " + ci_id));
}

TEST(EndToEnd, RunsTheValidatedTrajectoryAndRefusesAnother) {
  const auto dir = pneumo::test::TestDir();
  pneumo::model::Gains g = pneumo::test::HandTunedGains();
  const std::string gentle = PNEUMO_SOURCE_DIR "/data/trajectory_gentle.json";
  g.validation = pneumo::test::ValidationFor(g);
  g.validation["trajectory"] = pneumo::model::ToJson(pneumo::model::ReadTrajectory(gentle));
  const std::string gains = (dir / "gains.json").string();
  pneumo::model::WriteGains(gains, g);
  const std::string paper = PNEUMO_SOURCE_DIR "/data/trajectory_paper.json";
  const std::string log = (dir / "run.csv").string();

  const Output refused = RunCommand(kRun + " " + gains + " --allow-unverified --bench sim " +
                                    "--trajectory " + paper);
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_THAT(refused.out, HasSubstr("were validated on another trajectory"));

  const Output validated =
      RunCommand(kRun + " " + gains + " --allow-unverified --bench sim --log " + log);
  ASSERT_EQ(validated.exit_code, 0) << validated.out;
  EXPECT_THAT(validated.out, HasSubstr("trajectory: the one the gains were validated on"));
  const auto ran = pneumo::model::ReadLog(log);
  EXPECT_EQ(ran.size(), 1751u) << "7 s of the gentle trajectory, not the paper's 4.56 s";

  const Output other = RunCommand(kRun + " " + gains + " --allow-unverified --bench sim " +
                                  "--trajectory " + paper + " --allow-other-trajectory --log " + log);
  ASSERT_EQ(other.exit_code, 0) << other.out;
  EXPECT_EQ(Metadata(pneumo::model::ReadLog(log), "trajectory"),
            paper + ", not the one the gains were validated on (--allow-other-trajectory)");
}

TEST(EndToEnd, SimBenchRunsInProcess) {
  const auto dir = pneumo::test::TestDir();
  const Output r = RunCommand(kRun + " " + WorkingGains(dir) + " --allow-unverified --bench sim --log " +
                       (dir / "sim.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(pneumo::model::ReadLog((dir / "sim.csv").string()).size(), 1141u);
}

}  // namespace
