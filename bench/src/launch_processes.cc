// haul-launch's process supervision (launch_processes.h).
#include "launch_processes.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace haul::bench::internal {

using SteadyClock = std::chrono::steady_clock;

namespace {

double NowS() {
  return std::chrono::duration<double>(SteadyClock::now().time_since_epoch()).count();
}

// Reaps `c` (blocking unless WNOHANG in `options`); true when it had ended. Records how it ended
// and its CPU time (the process and its waited-for children, from wait4).
bool ReapChild(Child* c, int options) {
  int status = 0;
  rusage usage{};
  if (wait4(c->pid, &status, options, &usage) != c->pid) return false;
  c->running = false;
  if (WIFEXITED(status)) c->exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) c->term_signal = WTERMSIG(status);
  c->wall_s = NowS() - c->started_s;
  c->cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  return true;
}

}  // namespace

std::string Child::Describe() const {
  if (running) return "running";
  if (killed_by_schedule) return "killed by the schedule (SIGKILL)";
  if (term_signal != 0) {
    return std::string("ended by signal ") + strsignal(term_signal) +
           (killed ? " (did not stop in time)" : "");
  }
  return "exit " + std::to_string(exit_code);
}

bool Child::Crashed() const {
  if (killed_by_schedule) return false;
  if (killed) return true;
  if (term_signal != 0) return !(stop_sent && (term_signal == SIGTERM || term_signal == SIGINT));
  return false;
}

void ProcessGroup::Start(const std::string& name, const std::vector<std::string>& argv,
                         const std::string& log_path, bool append) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("haul-launch: fork failed for " + name);
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);
  Child c;
  c.name = name;
  c.pid = pid;
  c.running = true;
  c.argv = argv;
  c.log_path = log_path;
  c.started_s = NowS();
  for (const Child& earlier : children_) c.instance += earlier.name == name ? 1 : 0;
  children_.push_back(c);
}

bool ProcessGroup::Kill(const std::string& name) {
  Child* c = Latest(name);
  if (c == nullptr || !c->running) return false;
  c->killed_by_schedule = true;
  kill(-c->pid, SIGKILL);
  ReapChild(c, 0);
  return true;
}

bool ProcessGroup::Restart(const std::string& name) {
  const Child* c = Latest(name);
  if (c == nullptr || c->running) return false;
  const std::vector<std::string> argv = c->argv;
  const std::string log = c->log_path;
  if (std::FILE* f = std::fopen(log.c_str(), "a")) {
    std::fprintf(f, "---- haul-launch: %s restarted ----\n", name.c_str());
    std::fclose(f);
  }
  Start(name, argv, log, /*append=*/true);
  return true;
}

std::vector<std::string> ProcessGroup::Reap() {
  std::vector<std::string> ended;
  for (Child& c : children_) {
    if (!c.running) continue;
    if (ReapChild(&c, WNOHANG)) ended.push_back(c.name);
  }
  return ended;
}

void ProcessGroup::Stop(const std::vector<std::string>& names, double grace_s) {
  for (Child& c : children_) {
    if (!c.running || std::find(names.begin(), names.end(), c.name) == names.end()) continue;
    c.stop_sent = true;
    kill(-c.pid, SIGTERM);
  }
  const auto deadline = SteadyClock::now() + std::chrono::duration<double>(grace_s);
  while (SteadyClock::now() < deadline && AnyRunning(names)) {
    Reap();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (Child& c : children_) {
    if (!c.running || std::find(names.begin(), names.end(), c.name) == names.end()) continue;
    c.killed = true;
    kill(-c.pid, SIGKILL);
    ReapChild(&c, 0);
  }
  for (Child& c : children_) {  // stragglers left in a stopped child's group
    if (std::find(names.begin(), names.end(), c.name) != names.end()) kill(-c.pid, SIGKILL);
  }
}

void ProcessGroup::StopAll(double grace_s) {
  std::vector<std::string> names;
  for (const Child& c : children_) names.push_back(c.name);
  Stop(names, grace_s);
}

bool ProcessGroup::AnyRunning(const std::vector<std::string>& names) const {
  for (const Child& c : children_) {
    if (c.running && std::find(names.begin(), names.end(), c.name) != names.end()) return true;
  }
  return false;
}

const Child* ProcessGroup::Find(const std::string& name) const {
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
    if (it->name == name) return &*it;
  }
  return nullptr;
}

}  // namespace haul::bench::internal
