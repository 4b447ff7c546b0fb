#include "realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

namespace haul::agent {
namespace {

// Whether the effective capability set holds `bit` (linux/capability.h numbering).
bool HasCapability(int bit) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("CapEff:", 0) != 0) continue;
    const unsigned long long caps = std::stoull(line.substr(7), nullptr, 16);
    return ((caps >> bit) & 1ULL) != 0;
  }
  return false;
}

constexpr int kCapIpcLock = 14;

}  // namespace

std::string UseFifoScheduling(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error == 0) return "";
  struct rlimit limit {};
  getrlimit(RLIMIT_RTPRIO, &limit);
  return std::string("SCHED_FIFO priority ") + std::to_string(priority) + " refused (" +
         std::strerror(error) + "; RLIMIT_RTPRIO is " +
         (limit.rlim_cur == RLIM_INFINITY ? std::string("unlimited")
                                          : std::to_string(limit.rlim_cur)) +
         "): allow it with LimitRTPRIO=" + std::to_string(priority) +
         " and RestrictRealtime=no in the unit, or run as root";
}

std::string LockMemory() {
  struct rlimit limit {};
  getrlimit(RLIMIT_MEMLOCK, &limit);
  if (limit.rlim_cur != RLIM_INFINITY && !HasCapability(kCapIpcLock)) {
    return "memory not locked: RLIMIT_MEMLOCK is " + std::to_string(limit.rlim_cur) +
           " bytes, and a locked process under a finite limit can fail to allocate; allow it "
           "with LimitMEMLOCK=infinity in the unit, or run as root";
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0) {
    return std::string("memory not locked: mlockall: ") + std::strerror(errno);
  }
  return "";
}

}  // namespace haul::agent
