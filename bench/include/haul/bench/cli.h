#pragma once
// haul-bench: offline missions and micro-benchmarks from the command line.
//
//   haul-bench run --scenario FILE [--method fg] [--json OUT] [--steps N] [--loop MODE]
//                  [--repeat K] [--quiet]
//   haul-bench mapping [--robots N] [--repeats K]
//   haul-bench --help
//
// Exit codes: 0 success, 1 a run that failed at run time, 2 a usage error (unknown flag,
// missing or bad value, bad scenario file).

#include <iosfwd>
#include <string>
#include <vector>

#include "haul/common/process.h"  // the exit codes

namespace haul::bench {

// `args` excludes the program name. Results go to `out`; errors and progress to `err`.
int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

std::string UsageText();

}  // namespace haul::bench
