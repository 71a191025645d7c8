// `--threads 0` means all cores, in every command.
#pragma once

#include <algorithm>
#include <thread>

namespace pneumo::apps {

inline int ThreadsOrAllCores(int requested) {
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace pneumo::apps
