// haul-launch: see haul/bench/launch.h.
#include <iostream>
#include <string>
#include <vector>

#include "haul/bench/launch.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return haul::bench::Launch(args, std::cout, std::cerr);
}
