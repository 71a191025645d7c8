// What Linux gives a real-time loop on an ordinary host, asked for and reported: SCHED_FIFO for
// the calling thread, locked memory (no page fault in the loop), and a CPU to run on. Each is
// granted or refused on its own (EPERM without CAP_SYS_NICE / CAP_IPC_LOCK or rtprio and
// memlock limits), and the run says which, in its output and its log.
#pragma once

#include <string>

namespace pneumo::runtime {

struct RealtimeRequest {
  int fifo_priority{0};   // 1..99: SCHED_FIFO at this priority; 0: normal scheduling
  bool lock_memory{false};
  int cpu{-1};            // pin the calling thread to this CPU; -1: anywhere
};

struct RealtimeGrant {
  bool fifo{}, memory_locked{}, pinned{};
  // "SCHED_FIFO 80 granted; memory locked; pinned to CPU 1", with the reason of each refusal
  // ("SCHED_FIFO 80 refused (Operation not permitted: needs CAP_SYS_NICE or an rtprio limit)"),
  // "normal scheduling (not asked)" when nothing was asked.
  std::string text;
};

// Applies to the calling thread (the loop's); threads it starts afterwards inherit the
// policy, which is why the logger thread drops it. Throws std::invalid_argument for a priority
// outside 0..99 or a CPU that does not exist.
RealtimeGrant RequestRealtime(const RealtimeRequest& request);

}  // namespace pneumo::runtime
