// haul-launch's ground-truth input: haul-sim's truth CSV, the figures of a run measured from
// it (haul/bench/truth.h), and the timing traces (launch_truth.h).
#include "launch_truth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "haul/bench/truth.h"
#include "haul/planner/problem.h"
#include "haul/sim/metrics.h"

namespace haul::bench {

std::vector<TruthSample> LoadTruth(const std::string& path, const TeamConfig& team) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the ground-truth file");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty ground-truth file");
  std::unordered_map<std::string, size_t> column;
  {
    std::stringstream header(line);
    size_t i = 0;
    for (std::string name; std::getline(header, name, ',');) column[name] = i++;
  }
  auto index = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error(path + ": no column '" + name + "'");
    return it->second;
  };
  const size_t t = index("t_s"), px = index("payload_x_m"), py = index("payload_y_m"),
               pyaw = index("payload_yaw_rad");
  std::vector<std::array<size_t, 3>> robot_columns;
  std::vector<std::array<size_t, 2>> wheel_columns;  // empty without wheel columns
  bool wheels = true;
  for (const RobotConfig& r : team.robots) {
    const std::string p = "r" + std::to_string(r.id) + "_";
    robot_columns.push_back({index(p + "x_m"), index(p + "y_m"), index(p + "yaw_rad")});
    wheels = wheels && column.count(p + "left_radps") && column.count(p + "right_radps");
    if (wheels) wheel_columns.push_back({index(p + "left_radps"), index(p + "right_radps")});
  }
  if (!wheels) wheel_columns.clear();
  std::vector<TruthSample> samples;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) {
      char* end = nullptr;
      v.push_back(std::strtod(f.c_str(), &end));
      if (f.empty() || *end != '\0' || !std::isfinite(v.back())) {
        throw std::runtime_error(path + ": line " + std::to_string(line_no) + ", column " +
                                 std::to_string(v.size()) + ": expected a number, got '" + f + "'");
      }
    }
    if (v.size() < column.size()) continue;  // a last line cut short by the stop
    TruthSample s{v[t], {v[px], v[py], v[pyaw]}, {}};
    for (const auto& c : robot_columns) s.robots_W.push_back({v[c[0]], v[c[1]], v[c[2]]});
    for (const auto& c : wheel_columns) s.wheels_radps.emplace_back(v[c[0]], v[c[1]]);
    samples.push_back(s);
  }
  if (samples.empty()) throw std::runtime_error(path + ": no samples");
  return samples;
}

namespace {

std::vector<Pose2> PayloadPath(const std::vector<TruthSample>& truth) {
  std::vector<Pose2> path;
  for (const TruthSample& s : truth) path.push_back(s.payload_W);
  return path;
}

std::vector<std::vector<Vec2>> RobotPositions(const std::vector<TruthSample>& truth) {
  std::vector<std::vector<Vec2>> positions;
  for (const TruthSample& s : truth) {
    std::vector<Vec2> sample;
    for (const Pose2& X_WR : s.robots_W) sample.push_back(Position(X_WR));
    positions.push_back(sample);
  }
  return positions;
}

// Not sim::ComputeMetrics' deviation: a run has no index-aligned reference, so the initial path
// is the straight segment from the first payload pose to the goal, as a line.
double AvgDeviationFromStraightPath(const std::vector<Pose2>& path_W, const Vec2& goal_W) {
  const Vec2 start = Position(path_W.front());
  double deviation_sum = 0.0;
  for (const Pose2& X : path_W) {
    deviation_sum += planner::SegmentDistance(start, goal_W, Position(X));
  }
  return deviation_sum / static_cast<double>(path_W.size());
}

}  // namespace

RunMetrics ComputeRunMetrics(const TeamConfig& team, const std::vector<TruthSample>& truth) {
  RunMetrics m;
  const Vec2 goal = Position(team.planner.goal);
  const std::vector<Pose2> path = PayloadPath(truth);
  m.avg_deviation_m = AvgDeviationFromStraightPath(path, goal);
  m.path_length_m = sim::PathLength(path);
  m.distance_to_goal_m = sim::FinalDistance(path, goal);
  m.reached_goal = m.distance_to_goal_m <= team.planner.goal_tolerance_m;
  m.duration_s = truth.back().t_s - truth.front().t_s;
  std::vector<planner::Obstacle> obstacles;
  for (const Obstacle& o : team.obstacles) obstacles.push_back({{o.x_m, o.y_m}, o.radius_m});
  m.min_clearance_m = sim::MinClearance(path, obstacles, team.planner.system_radius_m);
  m.collision_free = obstacles.empty() || m.min_clearance_m >= 0.0;
  const sim::InterRobotError inter_robot = sim::InterRobotDistanceError(RobotPositions(truth));
  m.max_inter_robot_error_m = inter_robot.max_m;
  m.mean_inter_robot_error_m = inter_robot.mean_m;
  return m;
}

namespace {

// frame_number -> wall ns, the first time each frame appears in a trace file.
std::map<uint64_t, int64_t> ReadTrace(const std::string& path) {
  std::map<uint64_t, int64_t> trace;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    unsigned long long frame = 0;
    long long ns = 0;
    if (std::sscanf(line.c_str(), "%llu,%lld", &frame, &ns) == 2) trace.emplace(frame, ns);
  }
  return trace;
}

}  // namespace

std::vector<double> EndToEndLatenciesMs(const std::string& mocap_trace,
                                        const std::vector<std::string>& agent_traces) {
  const std::map<uint64_t, int64_t> sent = ReadTrace(mocap_trace);
  std::vector<double> latencies;
  for (const std::string& path : agent_traces) {
    for (const auto& [frame, written_ns] : ReadTrace(path)) {
      const auto it = sent.find(frame);
      if (it != sent.end() && written_ns >= it->second) {
        latencies.push_back(static_cast<double>(written_ns - it->second) * 1e-6);
      }
    }
  }
  return latencies;
}

}  // namespace haul::bench
