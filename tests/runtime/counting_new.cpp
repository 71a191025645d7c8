// The replaced global allocation functions, alone in their translation unit: no call site here
// sees both the malloc inside new and the free inside delete (GCC warns, wrongly, of a mismatched
// pair when it inlines both into one caller).
#include <atomic>
#include <cstdlib>
#include <new>

#include "runtime/counting_new.hpp"

namespace {
thread_local bool t_armed = false;
std::atomic<long> g_count{0};
}  // namespace

void* operator new(std::size_t size) {
  if (t_armed) g_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace pneumo::test {
void ArmAllocationCounter() {
  g_count = 0;
  t_armed = true;
}
long DisarmAllocationCounter() {
  t_armed = false;
  return g_count.load();
}
}  // namespace pneumo::test
