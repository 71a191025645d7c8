#include "text_to_stderr.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace pneumo::apps {

TextToStderr::TextToStderr(bool active) {
  if (!active) return;
  std::cout.flush();
  std::fflush(stdout);
  saved_stdout_ = ::dup(STDOUT_FILENO);
  if (saved_stdout_ < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
    throw std::runtime_error("--json: cannot set stdout aside");
}

TextToStderr::~TextToStderr() { Restore(); }

void TextToStderr::Restore() {
  if (saved_stdout_ < 0) return;
  std::cout.flush();
  std::fflush(stdout);
  (void)::dup2(saved_stdout_, STDOUT_FILENO);
  ::close(saved_stdout_);
  saved_stdout_ = -1;
}

}  // namespace pneumo::apps
