// Independent tasks spread as a Monte Carlo's runs are (distribution.hpp): task j on the process
// of rank j mod size(), on up to `threads` threads there; every process ends with every task's
// bytes, by position, whatever the number of processes and threads.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "pneumo/validate/distribution.hpp"

namespace pneumo::validate::detail {

// What an exception says (its what(), or "an unknown exception"), to send to other processes.
std::string What(const std::exception_ptr& error);

// `task(j)` must depend on j alone. When tasks throw, every process throws: the exception of
// the lowest position (on another process: its message, naming the process).
std::vector<std::string> RunTasks(std::size_t count, int threads, const Distribution* distribution,
                                  const std::function<std::string(std::size_t)>& task);

}  // namespace pneumo::validate::detail
