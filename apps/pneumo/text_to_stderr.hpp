// With --json, stdout carries the one JSON object and nothing else: while a TextToStderr is
// active, whatever the command prints for a person (printf, std::cout) goes to stderr instead.
// Used where the text comes from several places (validate, and the pipeline's steps).
#pragma once

namespace pneumo::apps {

class TextToStderr {
 public:
  explicit TextToStderr(bool active);
  ~TextToStderr();  // restores stdout
  TextToStderr(const TextToStderr&) = delete;
  TextToStderr& operator=(const TextToStderr&) = delete;

  // stdout is stdout again (before printing the JSON).
  void Restore();

 private:
  int saved_stdout_{-1};
};

}  // namespace pneumo::apps
