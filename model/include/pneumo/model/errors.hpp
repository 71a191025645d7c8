// Errors a user can cause (bad files, bad flags) and checks of public preconditions.
#pragma once

#include <stdexcept>
#include <string>

namespace pneumo::model {

// A malformed or inconsistent input file. The message always starts with the location:
// "FILE:LINE: column 'p_P': ..." for CSV, "FILE: /json/path: ..." for JSON.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Formats "file:line: column 'name': what" (line or column omitted when 0 / empty).
std::string Location(const std::string& file, int line, const std::string& column);

}  // namespace pneumo::model

// A caller broke a documented precondition of a public function.
#define PNEUMO_THROW_UNLESS(cond, what)                                          \
  do {                                                                           \
    if (!(cond)) throw std::invalid_argument(std::string(what) + " (" #cond ")"); \
  } while (false)

// A broken internal invariant: always on, aborts with the condition and its place.
#define PNEUMO_CHECK(cond) \
  do {                     \
    if (!(cond)) ::pneumo::model::detail::CheckFailed(#cond, __FILE__, __LINE__); \
  } while (false)

namespace pneumo::model::detail {
[[noreturn]] void CheckFailed(const char* condition, const char* file, int line);
}
