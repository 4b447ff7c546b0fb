#include "haul/common/process.h"

#include <atomic>
#include <cstdio>
#include <exception>
#include <vector>

#include "haul/common/yaml_config.h"

namespace haul {
namespace {

// The one piece of process-wide state: a signal handler can reach nothing else.
// A lock-free atomic: the handler may run on any thread (DDS's, CAN readers) while the main
// loop reads it.
std::atomic<int> g_received_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only use lock-free atomics");
void OnStopSignal(int signal) { g_received_signal = signal; }

int Exit(const std::string& program, const Outcome& outcome) {
  if (!outcome.why.empty()) {
    std::fprintf(stderr, "%s: exit %d: %s\n", program.c_str(), outcome.code, outcome.why.c_str());
  }
  return outcome.code;
}

}  // namespace

const StopSignal& StopSignal::Install() {
  static const StopSignal stop;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  return stop;
}

int StopSignal::Received() const { return g_received_signal.load(); }

int RunBody(const std::string& program, const std::function<Outcome(const StopSignal&)>& body) {
  try {
    return Exit(program, body(StopSignal::Install()));
  } catch (const UsageError& e) {
    return Exit(program, {kExitUsage, e.what()});
  } catch (const ConfigError& e) {
    return Exit(program, {kExitUsage, e.what()});
  } catch (const std::exception& e) {
    return Exit(program, {kExitRuntime, e.what()});
  }
}

int RunMain(Flags& flags, int argc, char** argv,
            const std::function<Outcome(const StopSignal& stop)>& body) {
  const std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  try {
    if (!flags.Parse(args)) {
      std::fputs(flags.Usage().c_str(), stdout);
      return kExitOk;
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n%s", flags.program().c_str(), e.what(), flags.Usage().c_str());
    return Exit(flags.program(), {kExitUsage, e.what()});
  }
  return RunBody(flags.program(), body);
}

}  // namespace haul
