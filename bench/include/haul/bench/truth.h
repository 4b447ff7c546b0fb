#pragma once
// A run's ground truth, as haul-sim records it (--truth), and the figures measured from it.
// haul-launch writes them into metrics.json; haul-drill judges its drills on them.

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

// Metrics of a run from its ground truth (`truth` not empty). Path length, distance to goal,
// clearance (between samples too, against the system radius plus each obstacle's radius) and
// inter-robot error (against the first sample's distances) as an offline mission's
// (haul/sim/metrics.h); the deviation against the straight segment from the first payload pose
// to the goal, where a mission has an index-aligned reference path.
RunMetrics ComputeRunMetrics(const TeamConfig& team, const std::vector<TruthSample>& truth);

}  // namespace haul::bench
