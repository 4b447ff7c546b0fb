#pragma once
// Child processes whose standard output a test driver reads line by line (haul-dds-rematch,
// haul-secure-start): started with fork/exec, their lines handed over as they come.

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

namespace haul::testing {

struct Child {
  pid_t pid = -1;
  int out_fd = -1;     // the read end of its stdout
  std::string buffer;  // a line not yet complete
};

// Starts argv[0] (a path) with `argv`, its stdout on a pipe (stderr as ours). Exits the driver
// (status 1) when it cannot fork or pipe.
Child StartChild(const std::vector<std::string>& argv);

// Sends `sig` (if still running), waits for it and closes its pipe.
void StopChild(Child* child, int sig);

// Waits up to `timeout_ms` for output and calls on_line(index in `children`, line) for every
// complete line read. Children already stopped (pid -1) are skipped.
void ReadLines(std::vector<Child>* children, int timeout_ms,
               const std::function<void(size_t, const std::string&)>& on_line);

// This executable's path (/proc/self/exe), or `argv0` when that cannot be read.
std::string SelfPath(const char* argv0);

}  // namespace haul::testing
