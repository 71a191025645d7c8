#include "pneumo/model/errors.hpp"

#include <cstdio>
#include <cstdlib>

namespace pneumo::model {

std::string Location(const std::string& file, int line, const std::string& column) {
  // Appends piece by piece (GCC 12 warns falsely, -Wrestrict, on "literal" + std::string here).
  std::string out = file;
  if (line > 0) {
    out += ':';
    out += std::to_string(line);
  }
  if (!column.empty()) {
    out += ": column '";
    out += column;
    out += '\'';
  }
  return out;
}

namespace detail {

void CheckFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "pneumo: internal check failed: %s at %s:%d\n", condition, file, line);
  std::fflush(stderr);
  std::abort();
}

}  // namespace detail
}  // namespace pneumo::model
