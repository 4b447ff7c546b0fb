#pragma once
// haul-launch's process supervision: the team's processes, each in its own process group, its
// output in a log file, killed, restarted and stopped by name. Internal to haul_launch.

#include <sys/types.h>

#include <string>
#include <vector>

namespace haul::bench::internal {

// One instance of a process the launcher started (a restart is a new instance).
struct Child {
  std::string name;
  pid_t pid = -1;
  bool running = false;
  int exit_code = -1;   // when it exited normally
  int term_signal = 0;  // when a signal ended it
  bool stop_sent = false;
  bool killed = false;  // needed SIGKILL
  std::vector<std::string> argv;
  std::string log_path;
  int instance = 1;                 // 2, 3, ... for restarts
  bool killed_by_schedule = false;  // a ScheduledAction's SIGKILL
  double started_s = 0.0;  // steady clock, s, when it was started
  double wall_s = 0.0;     // s from start to end (when ended)
  double cpu_s = -1.0;     // user + system CPU s of its whole run, from wait4 (-1: not ended)

  // CPU use in % of one core over its run; -1 while it runs.
  double CpuPercent() const { return cpu_s < 0 || wall_s <= 0 ? -1.0 : 100.0 * cpu_s / wall_s; }

  // "running", "exit 0", "ended by signal Killed", "killed by the schedule (SIGKILL)", ...
  std::string Describe() const;
  // A crash: ended on its own by a signal, or ended with an error before it was told to stop,
  // or would not stop when told.
  bool Crashed() const;
};

// Owns the child processes: each in its own process group, its output in a log file, and
// killed by the kernel if the launcher dies (PR_SET_PDEATHSIG). The destructor stops whatever
// still runs (SIGTERM, SIGKILL after 2 s). Not copyable: it owns the processes.
class ProcessGroup {
 public:
  ProcessGroup() = default;
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
  ~ProcessGroup() { StopAll(2.0); }

  // Forks and execs argv (argv[0]: the path), stdout and stderr into `log_path` (truncated, or
  // appended to). Throws std::runtime_error when fork fails.
  void Start(const std::string& name, const std::vector<std::string>& argv,
             const std::string& log_path, bool append = false);

  // SIGKILL to the running instance of `name` (its whole group), as a crash would end it.
  // False when it is not running.
  bool Kill(const std::string& name);

  // Starts `name` again with its arguments, its log appended to (as systemd's Restart= would).
  // False when it was never started or is still running.
  bool Restart(const std::string& name);

  // Reaps whatever has exited; returns the names of children that ended since the last call.
  std::vector<std::string> Reap();

  // SIGTERM to the named children (their whole groups), then SIGKILL after `grace_s`.
  void Stop(const std::vector<std::string>& names, double grace_s);
  void StopAll(double grace_s);

  bool AnyRunning(const std::vector<std::string>& names) const;

  // The latest instance of `name`; null when it was never started.
  const Child* Find(const std::string& name) const;
  const std::vector<Child>& children() const { return children_; }

 private:
  Child* Latest(const std::string& name) { return const_cast<Child*>(Find(name)); }
  std::vector<Child> children_;
};

}  // namespace haul::bench::internal
