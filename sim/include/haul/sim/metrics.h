#pragma once
// Mission metrics, as defined in section 4 of the MR.CAP reference notes.
//
// P_k is the executed centroid path, Q_k the straight-line initial path (index aligned; past
// the last reference index Q_k is the goal).
// - avg_deviation_m: (1 / K) sum_k |P_k - Q_k|_xy
// - path_length_m:   sum_k |P_k - P_{k-1}|_xy
// - distance_to_goal_m: |P_last - goal|_xy
// - inter-robot error: | |p_i(k) - p_j(k)| - |p_i(0) - p_j(0)| | over samples k and pairs
//   i < j; the max and the mean over all (k, pair)
// - clearance: distance from an obstacle to the executed path (segments, so between samples
//   too) minus the obstacle radius and the bubble radius; collision-free iff min >= 0
// - solve time: median, p90 (nearest rank), max and total over solves, around the solver only
//
// Path length, distance to goal, inter-robot error and clearance are computed by the trajectory
// functions at the end of this header, which haul-launch's run metrics (haul/bench/truth.h) use
// too. The deviation is not shared: a run has no index-aligned reference, so haul-launch
// measures the distance to the straight segment from the first pose to the goal instead.

#include <limits>
#include <vector>

#include "haul/sim/mission.h"
#include "haul/sim/scenario.h"

namespace haul::sim {

// p90 and p99 by nearest rank (the value at rank ceil(q n)), the median halfway between the
// middle two of an even count.
struct TimeStats {
  double median_ms = 0.0;
  double p90_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
  double total_ms = 0.0;
};
TimeStats Summarize(std::vector<double> samples_ms);

struct Metrics {
  bool reached_goal = false;
  double distance_to_goal_m = 0.0;
  double avg_deviation_m = 0.0;
  double max_inter_robot_error_m = 0.0;
  double mean_inter_robot_error_m = 0.0;
  double path_length_m = 0.0;
  // +infinity without obstacles.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  bool collision_free = true;
  int solves = 0;
  TimeStats solve_time;
  TimeStats setup_time;
  // Mean per solve of SolveSummary's breakdown (all zero for a solver that gives none), and of
  // the iterations.
  struct Breakdown {
    double setup_ms = 0.0, preprocess_ms = 0.0, evaluation_ms = 0.0, linear_solve_ms = 0.0,
           other_ms = 0.0, iterations = 0.0;
  } solve_breakdown;
  double mapping_time_ms = 0.0;
  double reset_time_ms = 0.0;
  double sim_time_s = 0.0;
};

Metrics ComputeMetrics(const Scenario& scenario, const MissionResult& result);

// ---- trajectory figures (offline missions and haul-launch's runs) --------------------------

// sum_k |P_k - P_{k-1}|_xy; 0 for fewer than two poses.
double PathLength(const std::vector<Pose2>& path_W);

// |P_last - goal|_xy; 0 for an empty path.
double FinalDistance(const std::vector<Pose2>& path_W, const Vec2& goal_W);

struct InterRobotError {
  double max_m = 0.0;
  double mean_m = 0.0;
};
// | |p_i(k) - p_j(k)| - |p_i(0) - p_j(0)| | over samples k and pairs i < j, against the first
// sample; every sample holds the same robots, in the same order. Zero for fewer than two robots.
InterRobotError InterRobotDistanceError(const std::vector<std::vector<Vec2>>& robots_W);

// Smallest distance from the obstacle's centre to the polyline through `path`, minus the
// obstacle radius and `bubble_radius_m`. +infinity without obstacles.
double MinClearance(const std::vector<Pose2>& path, const std::vector<planner::Obstacle>& obstacles,
                    double bubble_radius_m);

}  // namespace haul::sim
