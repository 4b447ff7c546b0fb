#pragma once
// haul-launch's report: DIR/metrics.json, DIR/paths.svg and the summary table it prints.
// Internal to haul_launch.

#include <string>
#include <vector>

#include "haul/bench/truth.h"
#include "haul/common/team_config.h"
#include "launch_processes.h"
#include "launch_truth.h"

namespace haul::bench::internal {

// What a run gave, for the report.
struct RunOutcome {
  std::string scenario;  // the scenario file's stem
  std::string method;    // what planned: the team file's planner.method, or --planner-arg --method
  std::string bus;
  RunMetrics metrics;
  std::vector<TruthSample> truth;
  std::vector<double> solve_ms, tick_ms, e2e_ms;
  LatencyBreakdown latency;  // e2e_ms's commands, hop by hop
  int planner_exit = -1;
  bool any_crashed = false;
  std::vector<Child> processes;
};

// The keys of `haul-bench run --json` (report.h), plus tick_time_ms, e2e_latency_ms,
// e2e_samples, duration_s, bus, planner_exit_code, any_process_crashed and processes; the path
// at every 5th truth sample.
std::string MetricsJson(const TeamConfig& team, const RunOutcome& r);
// DIR/latency.svg: the latency breakdown (latency_svg.h).
std::string LatencyPicture(const RunOutcome& r);
// The payload's and the robots' paths, the obstacles with their safety discs, start and goal.
std::string PathsSvg(const TeamConfig& team, const RunOutcome& r);
// haul-launch's summary table, one line per figure and per process.
std::string SummaryTable(const RunOutcome& r);

// "exp3_demo" for "sim/scenarios/exp3_demo.yaml".
std::string Stem(const std::string& path);

}  // namespace haul::bench::internal
