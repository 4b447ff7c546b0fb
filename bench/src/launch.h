#pragma once
// haul-launch: runs the whole simulated team through the real processes and writes a report.
//
//   haul-launch --config TEAM.yaml --scenario SIM.yaml --out DIR [--bus auto|SPEC]
//               [--timeout-s S] [--bin-dir DIR] [--planner-arg ARG]...
//
// Starts haul-sim (the plant: virtual ODrive axes on the CAN bus, NatNet mocap over UDP), one
// haul-agent per robot of the team file (haul-ros2-base, the simulated ROS 2 base driver, for a
// robot with interface ros2), haul-mocap-bridge and haul-planner; waits until the
// planner ends the mission (or the timeout); stops every process (agents first, so their stop
// frames still reach the controllers; SIGTERM, then SIGKILL after a grace period; each in its
// own process group and tied to the launcher's life, so nothing is left running); then writes
// DIR/metrics.json (the keys of `haul-bench run --json`, measured from the simulator's ground
// truth, plus e2e_latency_ms {median, p99} and what every process did), DIR/paths.svg and
// DIR/logs/ (every process's output, the ground truth and the traces). The last line printed is
// "report: DIR". Exit status 0 when the mission reached the goal and no process crashed.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "haul/common/se2.h"
#include "haul/common/team_config.h"

namespace haul::bench {

// Ground truth recorded by haul-sim (--truth): one sample every few ms.
struct TruthSample {
  double t_s = 0.0;
  Pose2 payload_W;
  std::vector<Pose2> robots_W;  // team-file order
  // (left, right) wheel speeds as the wheels turn, rad/s, team-file order; empty when the file
  // has no wheel columns.
  std::vector<std::pair<double, double>> wheels_radps = {};
};

// Parses haul-sim's truth CSV for the robots of `team`. Throws std::runtime_error naming the
// file, the line and the column for a malformed file.
std::vector<TruthSample> LoadTruth(const std::string& path, const TeamConfig& team);

struct RunMetrics {
  bool reached_goal = false;
  double distance_to_goal_m = 0.0;
  double avg_deviation_m = 0.0;  // mean distance of the payload path to the initial path
  double max_inter_robot_error_m = 0.0;
  double mean_inter_robot_error_m = 0.0;
  double path_length_m = 0.0;
  double min_clearance_m = 0.0;  // +inf without obstacles
  bool collision_free = true;
  double duration_s = 0.0;
};

// Metrics of a run from its ground truth: the initial path is the straight line from the first
// payload pose to the goal; clearance is measured between samples too, against the system
// radius plus each obstacle's radius; inter-robot error against the first sample's distances.
RunMetrics ComputeRunMetrics(const TeamConfig& team, const std::vector<TruthSample>& truth);

// End-to-end latency: for each mocap frame, from the simulator sending it (mocap trace:
// frame_number,send_wall_ns) to the first CAN frame an agent wrote for a command computed from
// it (agent traces: frame_number,can_write_wall_ns). Returns milliseconds, one per pair found.
std::vector<double> EndToEndLatenciesMs(const std::string& mocap_trace,
                                        const std::vector<std::string>& agent_traces);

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
  std::vector<ScheduledAction> actions;
  std::vector<ExtraProcess> extras;
};

struct ProcessOutcome {
  std::string name;
  int instance = 1;  // 2, 3, ... for restarts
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
  std::string summary;  // haul-launch's summary table
};

// Runs the team as haul-launch does and writes the same report into run.out_dir. Throws
// UsageError (flags.h) for a bad team file, std::runtime_error for a failed start.
TeamRunResult RunTeam(const TeamRun& run, std::ostream& err);

}  // namespace haul::bench
