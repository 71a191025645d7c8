#include <climits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "pneumo/identify/identify.hpp"

namespace pneumo::identify {

void KeepSolverMemory() {
#if defined(__GLIBC__)
  // Blocks up to glibc's largest threshold (32 MB) from the heap, not from mmap; and freed heap
  // kept, not trimmed back to the system.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
#endif
}

}  // namespace pneumo::identify
