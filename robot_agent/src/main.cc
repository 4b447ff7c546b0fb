// haul-agent: the robot agent process. See cli.cc for the flags and robot_agent/README.md.
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "runner.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  haul::agent::CliOptions options;
  const std::string error =
      haul::agent::ParseCli(std::vector<std::string>(argv + 1, argv + argc), &options);
  if (options.help) {
    std::cout << haul::agent::kUsage;
    return 0;
  }
  if (!error.empty()) {
    std::cerr << "haul-agent: " << error << "\n" << haul::agent::kUsage;
    return 2;
  }
  if (options.dry_run) return haul::agent::RunDryRun(options, std::cout, std::cerr);
  if (options.stop_motors) return haul::agent::RunStopMotors(options, std::cout, std::cerr);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return haul::agent::RunAgentProcess(options, &g_stop);
}
