#pragma once
// haul-bench: offline missions and micro-benchmarks from the command line.
//
//   haul-bench run --scenario FILE [--method fg] [--json OUT] [--steps N] [--loop MODE]
//                  [--repeat K] [--quiet]
//   haul-bench mapping [--robots N] [--repeats K]
//   haul-bench table1 | scalability | sweep | scenes | closed-loop ... (haul-bench --help)
//   haul-bench --help
//
// Exit codes: 0 success, 1 a run that failed at run time, 2 a usage error (unknown flag,
// missing or bad value, bad scenario file).

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "haul/common/process.h"  // the exit codes

namespace haul::bench {

// A command that lives outside this library (closed-loop, in haul-launch's, which needs the
// processes): haul-bench's main hands it in, so --help and the dispatch know it.
struct ExtraCommand {
  std::string name;
  std::string summary;  // one line for the command list
  std::function<int(const std::vector<std::string>&, std::ostream&, std::ostream&)> run;
  std::function<std::string()> usage;
};

// `args` excludes the program name. Results go to `out`; errors and progress to `err`.
int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
           const std::vector<ExtraCommand>& extra = {});

std::string UsageText(const std::vector<ExtraCommand>& extra = {});

}  // namespace haul::bench
