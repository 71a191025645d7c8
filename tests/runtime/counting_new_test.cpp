// The counting operator new of counting_new.cpp counts the armed thread's allocations.
#include <gtest/gtest.h>

#include "runtime/counting_new.hpp"

namespace pneumo::test {
namespace {

// The pointer escapes through a volatile, so the compiler may not elide the new/delete pair
// (C++14 lets it elide allocations nobody can observe).
int* volatile g_sink = nullptr;

TEST(CountingNew, CountsTheArmedThreadsAllocations) {
  ArmAllocationCounter();
  g_sink = new int(3);
  void* raw = ::operator new(64);
  const long n = DisarmAllocationCounter();
  ::operator delete(raw);
  delete g_sink;
  EXPECT_EQ(n, 2);
}

}  // namespace
}  // namespace pneumo::test
