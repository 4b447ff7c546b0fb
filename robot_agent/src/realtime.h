#pragma once
// Real-time scheduling and locked memory for haul-agent (the team file's
// agent.realtime_priority and agent.lock_memory; robot_agent/README.md). Each returns "" when
// done, or why not, for a warning: the agent then runs on as it would without.

#include <string>

namespace haul::agent {

// SCHED_FIFO at `priority` (1..99) for the calling thread only: the control loop and the CAN
// reader ask for it, Fast DDS's threads (created before) keep the normal policy. Needs root
// (CAP_SYS_NICE) or RLIMIT_RTPRIO >= priority (systemd: LimitRTPRIO=), and no
// RestrictRealtime=.
std::string UseFifoScheduling(int priority);

// mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT): every page stays in memory once touched, so
// the loop never waits for one to come back from swap; untouched thread stacks are not filled
// in. Refused unless RLIMIT_MEMLOCK is unlimited (systemd: LimitMEMLOCK=infinity) or the
// process has CAP_IPC_LOCK: under a finite limit a later allocation could fail.
std::string LockMemory();

}  // namespace haul::agent
