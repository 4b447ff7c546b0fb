#include <iostream>
#include <string>
#include <vector>

#include "haul/bench/cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return haul::bench::RunCli(args, std::cout, std::cerr);
}
