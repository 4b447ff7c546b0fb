#pragma once
// haul-bench's command line in a test: its exit status and what it printed.
#include <sstream>
#include <string>
#include <vector>

#include "haul/bench/cli.h"

namespace haul::bench::cli_testing {

struct Outcome {
  int code = -1;
  std::string out, err;
};

inline Outcome Cli(const std::vector<std::string>& args,
                   const std::vector<ExtraCommand>& extra = {}) {
  std::ostringstream out, err;
  Outcome o;
  o.code = RunCli(args, out, err, extra);
  o.out = out.str();
  o.err = err.str();
  return o;
}

}  // namespace haul::bench::cli_testing
