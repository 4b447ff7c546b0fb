#pragma once
// haul-launch: runs the whole simulated team through the real processes and writes a report.
//
//   haul-launch --config TEAM.yaml --scenario SIM.yaml --out DIR [--bus auto|SPEC]
//               [--timeout-s S] [--bin-dir DIR] [--planner-arg ARG]... [--sim-seed N]
//
// Starts haul-sim (the plant: virtual ODrive axes on the CAN bus, NatNet mocap over UDP), one
// haul-agent per robot of the team file (haul-ros2-base, the simulated ROS 2 base driver, for a
// robot with interface ros2), haul-mocap-bridge and haul-planner; waits until the
// planner ends the mission (or the timeout); stops every process (agents first, so their stop
// frames still reach the controllers; SIGTERM, then SIGKILL after a grace period; each in its
// own process group and tied to the launcher's life, so nothing is left running); then writes
// DIR/metrics.json (the keys of `haul-bench run --json`, measured from the simulator's ground
// truth, plus e2e_latency_ms {median, p99}, latency_breakdown_ms {HOP: {median, p90, p99, ...}} for
// each hop of kLatencyHops (launch_truth.h), and what every process did with its CPU use),
// DIR/paths.svg, DIR/latency.svg and DIR/logs/ (every process's output, the ground truth and
// the traces). The last line printed is "report: DIR". Exit status 0 when the mission reached
// the goal and no process crashed.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "haul/bench/truth.h"

namespace haul::bench {

// haul-launch's command line: `args` excludes the program name; the summary and the report
// line go to `out`, progress and errors to `err`. Returns the exit status above (2: bad
// arguments or a bad team file).
int Launch(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
std::string LaunchUsage();

// ---- one run, as code (haul-launch's command line and haul-drill both use it) -------------

// A process fault the launcher plays at a time since it started haul-sim: SIGKILL a process
// (its whole group), start it again with the same arguments and log (as systemd's Restart=
// would), or start an extra process (TeamRun::extras, e.g. a rogue DDS writer).
struct ScheduledAction {
  enum class Kind { kKill, kRestart, kStart };
  Kind kind = Kind::kKill;
  double at_s = 0.0;
  std::string process;  // "haul-planner", "haul-agent-<id>", "haul-mocap-bridge" or an extra's
};
struct ExtraProcess {
  std::string name;
  std::vector<std::string> argv;  // argv[0]: the executable's path
};

struct TeamRun {
  std::string team_file, scenario_file, out_dir;
  std::string bus = "auto";
  std::string bin_dir;
  double timeout_s = 150.0;
  std::vector<std::string> planner_args;
  double planner_start_s = 0.0;  // > 0: haul-planner starts this long after haul-sim
  uint64_t sim_seed = 0;         // > 0: haul-sim --seed (every random draw of the plant)
  std::vector<ScheduledAction> actions;
  std::vector<ExtraProcess> extras;
};

struct ProcessOutcome {
  std::string name;
  int instance = 1;     // 2, 3, ... for restarts
  std::string outcome;  // "exit 0", "ended by signal Killed", ...
  bool crashed = false;
  bool killed_by_schedule = false;  // a ScheduledAction's SIGKILL: expected, not a crash
};

// What the launcher did, on the wall clock (CLOCK_REALTIME ns): "start haul-agent-2",
// "kill haul-agent-2", "restart haul-agent-2", "ended haul-planner exit 0".
struct TimelineEntry {
  int64_t wall_ns = 0;
  std::string what;
};

struct TeamRunResult {
  std::string bus;
  RunMetrics metrics;
  std::vector<TruthSample> truth;
  int planner_exit = -1;  // of the last haul-planner; -signal when a signal ended it
  bool any_crashed = false;
  std::vector<ProcessOutcome> processes;
  std::vector<TimelineEntry> timeline;
  std::vector<double> e2e_ms;
  std::string method;             // the planning method the run used
  std::vector<double> solve_ms;   // the planner's solve time of every re-plan
  std::string summary;  // haul-launch's summary table
};

// Runs the team as haul-launch does and writes the same report into run.out_dir. Throws
// UsageError (haul/common/flags.h) for a bad team file, std::runtime_error for a failed start.
// Stops early, cleanly, on SIGINT or SIGTERM (it installs handlers for both).
TeamRunResult RunTeam(const TeamRun& run, std::ostream& err);

}  // namespace haul::bench
