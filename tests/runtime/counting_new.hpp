// A counting global operator new for this test binary (counting_new.cpp): while a thread
// has armed it, every allocation that thread makes is counted.
#pragma once

namespace pneumo::test {
void ArmAllocationCounter();     // resets the count and arms it on this thread
long DisarmAllocationCounter();  // disarms it; returns the allocations since arming
}  // namespace pneumo::test
