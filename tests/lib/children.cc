#include "children.h"

#include <poll.h>
#include <signal.h>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace haul::testing {

Child StartChild(const std::vector<std::string>& argv_s) {
  int fds[2];
  if (pipe(fds) != 0) {
    std::perror("pipe");
    std::exit(1);
  }
  // A stop signal sent just after fork must not reach the child's copy of our handler (which
  // exec then forgets, leaving a child that never stops): it waits, blocked, until the child
  // has the default action back.
  sigset_t stops, before;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigprocmask(SIG_BLOCK, &stops, &before);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    std::exit(1);
  }
  if (pid == 0) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    sigprocmask(SIG_SETMASK, &before, nullptr);
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> argv;
    for (const std::string& s : argv_s) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror("exec");
    _exit(127);
  }
  sigprocmask(SIG_SETMASK, &before, nullptr);
  close(fds[1]);
  return {pid, fds[0], ""};
}

void StopChild(Child* c, int sig) {
  if (c->pid <= 0) return;
  kill(c->pid, sig);
  waitpid(c->pid, nullptr, 0);
  if (c->out_fd >= 0) close(c->out_fd);
  c->pid = -1;
  c->out_fd = -1;
}

void ReadLines(std::vector<Child>* children, int timeout_ms,
               const std::function<void(size_t, const std::string&)>& on_line) {
  std::vector<pollfd> fds;
  for (const Child& c : *children) fds.push_back({c.pid > 0 ? c.out_fd : -1, POLLIN, 0});
  if (poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
  for (size_t i = 0; i < fds.size(); ++i) {
    if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP)) == 0) continue;
    char chunk[4096];
    const ssize_t n = read(fds[i].fd, chunk, sizeof(chunk));
    Child& c = (*children)[i];
    if (n == 0) {  // the child closed its output (it ended): poll would say POLLHUP for ever
      close(c.out_fd);
      c.out_fd = -1;
      continue;
    }
    if (n < 0) continue;
    c.buffer.append(chunk, static_cast<size_t>(n));
    for (size_t eol; (eol = c.buffer.find('\n')) != std::string::npos;) {
      const std::string line = c.buffer.substr(0, eol);
      c.buffer.erase(0, eol + 1);
      on_line(i, line);
    }
  }
}

std::string SelfPath(const char* argv0) {
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return argv0;
  return std::string(path, static_cast<size_t>(n));
}

}  // namespace haul::testing
