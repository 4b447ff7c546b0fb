#include "haul/sim/metrics.h"

#include <algorithm>
#include <limits>
#include <cmath>

namespace haul::sim {
namespace {

// (1 / K) sum_k |P_k - Q_k|_xy against the index-aligned reference, past its end the goal.
double AvgDeviation(const Scenario& s, const MissionResult& r) {
  const std::vector<Pose2>& P = r.path_W;
  double deviation = 0.0;
  for (size_t k = 0; k < P.size(); ++k) {
    const Pose2& Q = k < r.reference_W.size() ? r.reference_W[k] : s.task.goal_W;
    deviation += Distance(Position(P[k]), Position(Q));
  }
  return P.empty() ? 0.0 : deviation / static_cast<double>(P.size());
}

void PathMetrics(const Scenario& s, const MissionResult& r, Metrics* m) {
  m->avg_deviation_m = AvgDeviation(s, r);
  m->path_length_m = PathLength(r.path_W);
  m->distance_to_goal_m = FinalDistance(r.path_W, Position(s.task.goal_W));
}

// The smallest clearance of any robot's disc along its traced path (between samples too).
double FootprintClearance(const Scenario& scenario, const MissionResult& result) {
  double clearance = std::numeric_limits<double>::infinity();
  for (size_t robot = 0; robot < scenario.robots.size(); ++robot) {
    std::vector<Pose2> path;
    for (const std::vector<Vec2>& sample : result.robots_trace_W) {
      path.push_back({sample[robot].x_m, sample[robot].y_m, 0.0});
    }
    clearance = std::min(clearance,
                         MinClearance(path, scenario.task.obstacles, scenario.robot_radius_m));
  }
  return clearance;
}

}  // namespace

TimeStats Summarize(std::vector<double> samples_ms) {
  TimeStats t;
  if (samples_ms.empty()) return t;
  std::sort(samples_ms.begin(), samples_ms.end());
  const size_t n = samples_ms.size();
  t.median_ms = n % 2 == 1 ? samples_ms[n / 2] : 0.5 * (samples_ms[n / 2 - 1] + samples_ms[n / 2]);
  auto nearest_rank = [&samples_ms, n](double q) {
    const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
    return samples_ms[std::min(n, std::max<size_t>(rank, 1)) - 1];
  };
  t.p90_ms = nearest_rank(0.9);
  t.p99_ms = nearest_rank(0.99);
  t.max_ms = samples_ms.back();
  for (double v : samples_ms) t.total_ms += v;
  return t;
}

double PathLength(const std::vector<Pose2>& path_W) {
  double length = 0.0;
  for (size_t k = 1; k < path_W.size(); ++k) {
    length += Distance(Position(path_W[k]), Position(path_W[k - 1]));
  }
  return length;
}

double FinalDistance(const std::vector<Pose2>& path_W, const Vec2& goal_W) {
  return path_W.empty() ? 0.0 : Distance(Position(path_W.back()), goal_W);
}

InterRobotError InterRobotDistanceError(const std::vector<std::vector<Vec2>>& robots_W) {
  InterRobotError error;
  if (robots_W.empty() || robots_W.front().size() < 2) return error;
  const std::vector<Vec2>& first = robots_W.front();
  const size_t n = first.size();
  double sum = 0.0;
  double count = 0.0;
  for (const std::vector<Vec2>& sample : robots_W) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        const double e = std::abs(Distance(sample[i], sample[j]) - Distance(first[i], first[j]));
        error.max_m = std::max(error.max_m, e);
        sum += e;
        count += 1.0;
      }
    }
  }
  error.mean_m = sum / count;
  return error;
}

double MinClearance(const std::vector<Pose2>& path, const std::vector<planner::Obstacle>& obstacles,
                    double bubble_radius_m) {
  double clearance = std::numeric_limits<double>::infinity();
  for (const planner::Obstacle& o : obstacles) {
    for (size_t k = 0; k < path.size(); ++k) {
      const Vec2 a = Position(path[k]);
      const Vec2 b = k + 1 < path.size() ? Position(path[k + 1]) : a;
      const double d = planner::SegmentDistance(a, b, o.center_W);
      clearance = std::min(clearance, d - o.radius_m - bubble_radius_m);
    }
  }
  return clearance;
}

Metrics ComputeMetrics(const Scenario& scenario, const MissionResult& result) {
  Metrics m;
  m.reached_goal = result.reached_goal;
  PathMetrics(scenario, result, &m);
  const InterRobotError inter_robot = InterRobotDistanceError(result.robots_W);
  m.max_inter_robot_error_m = inter_robot.max_m;
  m.mean_inter_robot_error_m = inter_robot.mean_m;
  const double bubble = scenario.planner.problem.system_radius_m;
  m.min_clearance_m = MinClearance(result.path_W, scenario.task.obstacles, bubble);
  if (scenario.footprints) {
    m.min_clearance_m = std::min(m.min_clearance_m, FootprintClearance(scenario, result));
  }
  m.collision_free = m.min_clearance_m >= 0.0;
  m.solves = static_cast<int>(result.solves.size());
  std::vector<double> solve_ms, setup_ms;
  Metrics::Breakdown& b = m.solve_breakdown;
  for (const planner::SolveSummary& s : result.solves) {
    solve_ms.push_back(1e3 * s.solve_time_s);
    setup_ms.push_back(1e3 * s.setup_time_s);
    b.setup_ms += 1e3 * s.setup_time_s;
    b.preprocess_ms += 1e3 * s.preprocess_time_s;
    b.evaluation_ms += 1e3 * s.evaluation_time_s;
    b.linear_solve_ms += 1e3 * s.linear_solve_time_s;
    b.other_ms += 1e3 * s.other_solver_time_s;
    b.iterations += s.iterations;
  }
  const double n = std::max<size_t>(1, result.solves.size());
  for (double* v : {&b.setup_ms, &b.preprocess_ms, &b.evaluation_ms, &b.linear_solve_ms,
                    &b.other_ms, &b.iterations}) {
    *v /= n;
  }
  m.solve_time = Summarize(solve_ms);
  m.setup_time = Summarize(setup_ms);
  m.mapping_time_ms = 1e3 * result.mapping_time_s;
  m.reset_time_ms = 1e3 * result.reset_time_s;
  m.sim_time_s = result.sim_time_s;
  return m;
}

}  // namespace haul::sim
