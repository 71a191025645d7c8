#include "pneumo/validate/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace pneumo::validate {

ProgressLine::ProgressLine(std::string what, bool enabled)
    : what_(std::move(what)), enabled_(enabled), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressLine::~ProgressLine() { Finish(); }

bool ProgressLine::StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

void ProgressLine::Update(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another worker is printing: skip, never wait
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
  std::fprintf(stderr, "\r  %zu/%zu %s  %3.0f %%  %.0f/s  ETA %.1f s   ", done, total,
               what_.c_str(), 100.0 * static_cast<double>(done) / static_cast<double>(total),
               rate, eta);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::Finish() {
  const std::lock_guard lock(mutex_);
  if (!shown_) return;
  std::fprintf(stderr, "\r%*s\r", 70, "");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace pneumo::validate
