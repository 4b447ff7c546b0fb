// haul-drill: see drill.h.
#include <iostream>
#include <string>
#include <vector>

#include "drill.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return haul::bench::DrillMain(args, std::cout, std::cerr);
}
