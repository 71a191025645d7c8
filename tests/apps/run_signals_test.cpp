// pneumo-run and the signals that end a session: each one that a terminal, an ssh session or a
// supervisor sends must brake and stop the bench (exit 130, "interrupted"), never kill the
// process with the valves where the law left them. The signal is sent once the program says its
// handlers are in place, so the outcome does not depend on timing.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using ::testing::HasSubstr;

const std::string kRun = PNEUMO_BINARY_DIR "/apps/pneumo-run";
const std::string kData = PNEUMO_SOURCE_DIR "/data";

struct Ended {
  int exit_code{-1};
  bool killed_by_signal{};
  std::string out;
};

// Runs pneumo-run on the virtual rig at real time, sends `signal_number` once it has printed its
// "real time:" line, and collects what it printed until it exits.
Ended RunAndSignal(int signal_number) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return {};
  const pid_t child = ::fork();
  if (child == 0) {
    ::dup2(pipe_fds[1], 1);
    ::dup2(pipe_fds[1], 2);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    ::execl(kRun.c_str(), kRun.c_str(), (kData + "/gains_hand_tuned.json").c_str(), "--bench",
            "sim", "--sim-real-time", "--allow-unverified", nullptr);
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  FILE* from_child = ::fdopen(pipe_fds[0], "r");
  Ended e;
  char line[4096];
  bool signalled = false;
  while (std::fgets(line, sizeof line, from_child) != nullptr) {
    e.out += line;
    if (!signalled && e.out.find("pneumo-run: real time:") != std::string::npos) {
      ::kill(child, signal_number);
      signalled = true;
    }
  }
  std::fclose(from_child);
  int status = 0;
  ::waitpid(child, &status, 0);
  e.killed_by_signal = WIFSIGNALED(status);
  e.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return e;
}

class RunSignals : public ::testing::TestWithParam<int> {};

TEST_P(RunSignals, BrakeAndStopTheBenchInsteadOfKillingTheProcess) {
  const Ended e = RunAndSignal(GetParam());
  EXPECT_FALSE(e.killed_by_signal) << e.out;
  EXPECT_EQ(e.exit_code, 130) << e.out;
  EXPECT_THAT(e.out, HasSubstr("interrupted")) << e.out;
}

INSTANTIATE_TEST_SUITE_P(TerminalAndSupervisorSignals, RunSignals,
                         ::testing::Values(SIGINT, SIGTERM, SIGHUP, SIGQUIT),
                         [](const ::testing::TestParamInfo<int>& param) {
                           switch (param.param) {
                             case SIGINT: return std::string("SIGINT");
                             case SIGTERM: return std::string("SIGTERM");
                             case SIGHUP: return std::string("SIGHUP");
                             default: return std::string("SIGQUIT");
                           }
                         });

}  // namespace
