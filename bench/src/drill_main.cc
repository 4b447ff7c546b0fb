// haul-drill: see haul/bench/drill.h.
#include <iostream>
#include <string>
#include <vector>

#include "haul/bench/drill.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return haul::bench::DrillMain(args, std::cout, std::cerr);
}
