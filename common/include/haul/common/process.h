#pragma once
// The process shell of haul's executables and test peers: exit codes, the stop signal and the
// error tail of main(). A main reads (haul-bench, haul-launch and haul-drill instead end in
// their library entry points, which take output streams for their unit tests, with the same
// exit codes):
//
//   int main(int argc, char** argv) {
//     Options o;
//     haul::Flags flags("haul-planner", "--config FILE [--domain ID]");
//     ...add o's flags...
//     return haul::RunMain(flags, argc, argv, [&](const haul::StopSignal& stop) {
//       ...run until done or stop.Received()...;
//       return haul::Outcome{haul::kExitOk, "goal reached"};
//     });
//   }
//
// RunMain parses the flags (--help: the usage on stdout, exit 0; a UsageError: the error, the
// usage, exit 2), installs SIGINT/SIGTERM, runs the body and maps what it throws: UsageError and
// ConfigError exit 2, any other std::exception exit 1. It ends with one line on stderr,
// "PROGRAM: exit N: why", whenever there is a why.

#include <csignal>
#include <functional>
#include <string>

#include "haul/common/flags.h"

namespace haul {

// The exit codes every haul program shares; a program may add its own above 2 (haul-planner's 3,
// a mission stopped by a fault) and says so in its usage.
inline constexpr int kExitOk = 0;       // done: the job finished, or a stop signal ended it
inline constexpr int kExitRuntime = 1;  // failed while running: bus, DDS, a peer, a time limit
inline constexpr int kExitUsage = 2;    // a bad flag, file, key or value; nothing was started

// How a body ended: its exit code and, for the last line, why ("" prints no line).
struct Outcome {
  Outcome(int code_in = kExitOk, std::string why_in = "")  // NOLINT: an int is an Outcome
      : code(code_in), why(std::move(why_in)) {}
  int code;
  std::string why;
};

// SIGINT and SIGTERM, recorded. There is one per process (a signal handler can reach nothing
// else); Install() is idempotent.
class StopSignal {
 public:
  static const StopSignal& Install();
  // The signal received (SIGINT or SIGTERM), 0 while none.
  int Received() const;
  bool Requested() const { return Received() != 0; }

 private:
  StopSignal() = default;
};

// The main() shell described above. `body` runs after the flags were read.
int RunMain(Flags& flags, int argc, char** argv,
            const std::function<Outcome(const StopSignal& stop)>& body);

// The shell without flags: for mains whose arguments are read by the body (RunMain's parse with
// no flags would refuse them). Maps the body's throws and prints the exit line as RunMain does.
int RunBody(const std::string& program, const std::function<Outcome(const StopSignal&)>& body);

}  // namespace haul
