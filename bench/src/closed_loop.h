#pragma once
// haul-bench closed-loop: the planning methods compared through the whole simulated team
// (haul-sim, the agents, the bridge, haul-planner; haul-launch's RunTeam), seed by seed and
// method by method interleaved, so machine load and the plant's random draws hit every
// method alike.
//
//   haul-bench closed-loop --config TEAM.yaml --scenario SIM.yaml --out DIR
//       [--methods LIST] [--seeds N] [--first-seed S] [--paper NAME] [--bus auto|SPEC]
//       [--timeout-s S] [--bin-dir DIR] [--json OUT] [--quiet]
//
// Each run's report (haul-launch's metrics.json, paths.svg, logs/) is kept in
// DIR/METHOD-sSEED/. The table: per method, over its runs, how many reached the goal, the
// median goal error and average deviation, the largest and the median max inter-robot error,
// the median mean inter-robot error, the smallest clearance, the collisions, the median path
// length, the re-plans' solve time (median and p99 over every re-plan of every run) and the
// crashed runs; with --paper exp2, the paper's Table III beside it.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "haul/bench/truth.h"

namespace haul::bench {

struct ClosedLoopRun {
  std::string method;
  uint64_t seed = 1;
  RunMetrics metrics;
  std::vector<double> solve_ms;
  bool crashed = false;  // a process crashed, or the planner did not end the mission with 0
};

// The table of the runs, one row per method in `methods` order. `paper`: "" or "exp2".
std::string ClosedLoopTable(const std::vector<std::string>& methods,
                            const std::vector<ClosedLoopRun>& runs, const std::string& paper);

// Which method is best on deviation, max inter-robot error and goal error (medians over
// runs that reached the goal), and whether fg is under the paper's row on each.
std::string ClosedLoopVerdict(const std::vector<std::string>& methods,
                              const std::vector<ClosedLoopRun>& runs, const std::string& paper);

int ClosedLoop(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
std::string ClosedLoopUsage();

}  // namespace haul::bench
