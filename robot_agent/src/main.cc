// haul-agent: the robot agent process. See cli.cc for the flags and robot_agent/README.md.
#include <iostream>

#include "cli.h"
#include "haul/common/process.h"
#include "runner.h"

namespace {

// One of the three forms of the command line (cli.h), after the flags were read.
haul::Outcome RunForm(const haul::agent::CliOptions& options, const haul::StopSignal& stop) {
  haul::agent::CheckCli(options);
  if (options.dry_run) return haul::agent::RunDryRun(options, std::cout, std::cerr);
  if (options.stop_motors) return haul::agent::RunStopMotors(options, std::cout, std::cerr);
  return haul::agent::RunAgentProcess(options, stop);
}

}  // namespace

int main(int argc, char** argv) {
  haul::agent::CliOptions options;
  haul::Flags flags = haul::agent::MakeCliFlags(&options);
  return haul::RunMain(flags, argc, argv,
                       [&options](const haul::StopSignal& stop) { return RunForm(options, stop); });
}
