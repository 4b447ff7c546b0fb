#include <iostream>
#include <string>
#include <vector>

#include "closed_loop.h"
#include "haul/bench/cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const std::vector<haul::bench::ExtraCommand> extra = {
      {"closed-loop", "the methods through the whole simulated team (haul-launch), seeds "
                      "interleaved", haul::bench::ClosedLoop, haul::bench::ClosedLoopUsage}};
  return haul::bench::RunCli(args, std::cout, std::cerr, extra);
}
