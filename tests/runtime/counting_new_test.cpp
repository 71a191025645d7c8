// The counting operator new of counting_new.cpp counts the armed thread's allocations.
#include <gtest/gtest.h>

#include "runtime/counting_new.hpp"

namespace pneumo::test {
namespace {

TEST(CountingNew, CountsTheArmedThreadsAllocations) {
  ArmAllocationCounter();
  auto* p = new int(3);
  const long n = DisarmAllocationCounter();
  delete p;
  EXPECT_EQ(n, 1);
}

}  // namespace
}  // namespace pneumo::test
