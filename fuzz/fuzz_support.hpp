// Shared by the libFuzzer targets. A reader must either return a value or throw
// pneumo::model::FormatError; the targets catch only that, so any other exception escaping
// (std::bad_alloc, nlohmann's, std::out_of_range, std::invalid_argument) aborts and is reported
// as a crash. FUZZ_REQUIRE checks what a value that was read must satisfy.
#pragma once

#include <cstdio>
#include <cstdlib>

#define FUZZ_REQUIRE(cond)                                                              \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (false)
