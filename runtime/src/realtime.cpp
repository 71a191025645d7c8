#include "pneumo/runtime/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pneumo::runtime {
namespace {

std::string Refused(const std::string& what, int error, const char* needs) {
  return what + " refused (" + std::strerror(error) + ": needs " + needs + ")";
}

}  // namespace

RealtimeGrant RequestRealtime(const RealtimeRequest& request) {
  if (request.fifo_priority < 0 || request.fifo_priority > 99)
    throw std::invalid_argument("real time: the SCHED_FIFO priority must be in 1..99 (0: none), not " +
                                std::to_string(request.fifo_priority));
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  if (request.cpu < -1 || (request.cpu >= 0 && (request.cpu >= cpus || request.cpu >= CPU_SETSIZE)))
    throw std::invalid_argument("real time: CPU " + std::to_string(request.cpu) +
                                " does not exist (this host has " + std::to_string(cpus) + ")");
  RealtimeGrant grant;
  std::string text;
  const auto add = [&text](const std::string& part) { text += (text.empty() ? "" : "; ") + part; };

  if (request.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = request.fifo_priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    grant.fifo = error == 0;
    const std::string what = "SCHED_FIFO " + std::to_string(request.fifo_priority);
    add(grant.fifo ? what + " granted"
                   : Refused(what, error, "CAP_SYS_NICE or an rtprio limit (ulimit -r)"));
  } else {
    add("normal scheduling (not asked)");
  }
  if (request.lock_memory) {
    grant.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    add(grant.memory_locked
            ? "memory locked"
            : Refused("memory lock", errno, "CAP_IPC_LOCK or a larger memlock limit (ulimit -l)"));
  }
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(request.cpu, &set);
    const int error = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    grant.pinned = error == 0;
    const std::string what = "CPU " + std::to_string(request.cpu);
    add(grant.pinned ? "pinned to " + what
                     : Refused(what, error, "a CPU in this process's cpuset (taskset -p)"));
  }
  grant.text = text;
  return grant;
}

}  // namespace pneumo::runtime
