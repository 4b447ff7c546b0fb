// haul-launch: see launch.h.
#include <iostream>
#include <string>
#include <vector>

#include "launch.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return haul::bench::Launch(args, std::cout, std::cerr);
}
