#include <climits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "pneumo/identify/identify.hpp"

namespace pneumo::identify {

void KeepSolverMemory() {
#if defined(__GLIBC__)
  // Blocks up to glibc's largest threshold from the heap, not from mmap (32 MB on 64-bit; a
  // 32-bit glibc refuses it and keeps its own); and the freed heap kept, not trimmed back.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
#endif
}

}  // namespace pneumo::identify
