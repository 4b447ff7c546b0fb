#pragma once
// haul-bench sweep --grid FILE [--json OUT] [--quiet]
//
// The paper tuned every method by an exhaustive search over its parameters, keeping sets whose
// distance to goal is below 0.06 m and whose time is within 80 ms. This runs the same search
// over a grid given in YAML, for the factor graph and the baselines alike, and reports the best
// set of each method. Grid file (keys checked; every bad field named):
//
//   scenario: exp1_table1.yaml      # relative to the grid file
//   criteria: {max_distance_to_goal_m: 0.06, max_time_ms: 80, require_collision_free: true}
//   rank_by: time                   # time | distance_to_goal | avg_deviation | path_length
//   methods:
//     fg:       {state_sigma: [..], terminal_sigma: [..], control_sigma: [..],
//                motion_sigma: [..], obstacle_sigma: [..], tolerance: [..]}
//     mpc-c-g:  {w_state: [..], w_terminal: [..], w_control: [..], tolerance: [..]}
//     mpc-p-g:  {w_state: [..], w_terminal: [..], w_control: [..], w_motion: [..],
//                w_obstacle: [..], tolerance: [..]}
//
// Every parameter is a list of values; the sweep runs the Cartesian product. Unlisted
// parameters keep the method's preset. "time" is the mission's solver time.

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace haul::bench {

struct SweepCriteria {
  double max_distance_to_goal_m = 0.06;
  double max_time_ms = 80.0;
  bool require_collision_free = true;
};

struct SweepEntry {
  std::string method;
  std::map<std::string, double> parameters;
  bool passed = false;
  double time_ms = 0.0;
  double distance_to_goal_m = 0.0;
  double avg_deviation_m = 0.0;
  double path_length_m = 0.0;
  bool collision_free = false;
};

struct SweepResult {
  std::vector<SweepEntry> entries;
  // Index into entries of each method's best passing set; absent when none passed.
  std::map<std::string, size_t> best;
};

// Loads the grid and runs it. Throws haul::ConfigError naming the file and key for a bad grid.
SweepResult RunSweepFile(const std::string& grid_file, std::ostream* progress);

int Sweep(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
std::string SweepUsage();  // its flags, for haul-bench --help

}  // namespace haul::bench
