// Running a command line as a user would, for the end-to-end tests of the CLIs.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace pneumo::test {

struct Output {
  int exit_code;
  std::string out;  // stdout and stderr together
};

// Everything `pipe` prints until it closes.
inline std::string ReadAll(FILE* pipe) {
  std::string out;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe)) out += buffer.data();
  return out;
}

// Runs `command` with sh, stderr folded into stdout; exit code -1 when it cannot start.
inline Output RunCommand(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  std::string out = ReadAll(pipe);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

// Runs `command` with sh, stdout and stderr apart (stderr through the file `stderr_path`): for
// the commands whose stdout must carry one JSON object alone.
struct SplitOutput {
  int exit_code;
  std::string out, err;
};

inline SplitOutput RunCommandSplit(const std::string& command, const std::string& stderr_path) {
  FILE* pipe = popen((command + " 2>" + stderr_path).c_str(), "r");
  if (pipe == nullptr) return {-1, "", "popen failed"};
  std::string out = ReadAll(pipe);
  const int status = pclose(pipe);
  std::string err;
  if (FILE* f = std::fopen(stderr_path.c_str(), "r")) {
    err = ReadAll(f);
    std::fclose(f);
  }
  return {WEXITSTATUS(status), out, err};
}

}  // namespace pneumo::test
