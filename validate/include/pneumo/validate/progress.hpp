// A one-line progress report with an ETA on stderr ("\r  812/1129 runs  72 %  2310 runs/s  ETA
// 0.1 s"), only when stderr is a terminal, at most 5 times a second. Thread-safe.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace pneumo::validate {

class ProgressLine {
 public:
  // enabled: normally StderrIsTerminal().
  ProgressLine(std::string what, bool enabled);
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine();

  void Update(std::size_t done, std::size_t total);
  // Clears the line (also done by the destructor).
  void Finish();

  static bool StderrIsTerminal();

 private:
  std::string what_;
  bool enabled_;
  bool shown_{false};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace pneumo::validate
