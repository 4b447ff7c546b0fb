#pragma once
// Comparisons of planning methods on the same scenario, in one process, interleaved
// (fg, mpc-c-g, ..., fg, mpc-c-g, ...), so machine load hits every method alike and every
// ratio we print comes from one invocation.
//
//   haul-bench table1 [--scenario FILE] [--repeat K] [--json OUT] [--quiet]
//     The paper's Table I: Experiment 1 with fg and the four MPC variants, ours beside the
//     paper's figures, plus fg's time ratio to each MPC.
//   haul-bench scalability [--scenario FILE] [--robots LIST] [--obstacles LIST]
//                          [--methods LIST] [--repeat K] [--json OUT] [--svg-dir DIR] [--quiet]
//     The paper's Fig. 4: time against robot count and against obstacle count.

#include <iosfwd>
#include <string>
#include <vector>

#include "haul/sim/metrics.h"
#include "haul/sim/mission.h"
#include "haul/sim/scenario.h"

namespace haul::bench {

struct MethodRuns {
  std::string method;
  sim::MissionResult last_result;  // the last repeat's mission
  sim::Metrics last_metrics;
  std::vector<double> solver_total_ms;   // one per repeat: solver time of the whole mission
  std::vector<double> mapping_total_ms;  // one per repeat: per-robot mapping of the mission

  double MedianSolverMs() const;
  double MedianTotalMs() const;  // solver + mapping, the paper's "optimisation time"
};

// Runs each method `repeats` times, interleaved. `progress` (may be null) is called after each
// mission with a short description.
std::vector<MethodRuns> RunInterleaved(const sim::Scenario& scenario,
                                       const std::vector<std::string>& methods, int repeats,
                                       const std::function<void(const std::string&)>& progress);

// The scenario with `robots` robots: the scenario's own formation repeated (robot i takes
// offset i mod n, as the authors generated their 4..128-robot runs), so the bubble, the limits
// and the optimisation stay the same and only the per-robot work grows.
sim::Scenario WithRobotCount(const sim::Scenario& scenario, int robots);
// The scenario with its first `count` obstacles of the scalability list: the five paper
// obstacles in order, then (6, -0.4) and (1.5, 0.35).
sim::Scenario WithObstacleCount(const sim::Scenario& scenario, int count);

// Throws UsageError "--methods: unknown method 'X' (known: ...)" for a name no planner has.
void CheckMethods(const std::vector<std::string>& methods);

int Table1(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int Scalability(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
// Their flags, for haul-bench --help.
std::string Table1Usage();
std::string ScalabilityUsage();

}  // namespace haul::bench
