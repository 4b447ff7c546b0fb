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
#include <set>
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

// The columns of a haul-agent --trace row (its header names them), or of a haul-sim
// --mocap-trace row (the first two).
struct TraceRow {
  unsigned long long frame = 0;
  long long ns[7] = {};  // CAN written, then frame received .. command written, agent received
  int fields = 0;
};

std::vector<TraceRow> ReadTraceRows(const std::string& path) {
  std::vector<TraceRow> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    TraceRow r;
    r.fields = std::sscanf(line.c_str(), "%llu,%lld,%lld,%lld,%lld,%lld,%lld,%lld", &r.frame,
                           &r.ns[0], &r.ns[1], &r.ns[2], &r.ns[3], &r.ns[4], &r.ns[5], &r.ns[6]);
    if (r.fields >= 2) rows.push_back(r);
  }
  return rows;
}

// frame_number -> when haul-sim sent it (the first row per frame).
std::map<uint64_t, int64_t> ReadSent(const std::string& path) {
  std::map<uint64_t, int64_t> sent;
  for (const TraceRow& r : ReadTraceRows(path)) sent.emplace(r.frame, r.ns[0]);
  return sent;
}

// The stamps of one agent row in the order of the way: sent, bridge received, bridge wrote,
// planner received, tick start, command written, agent received, CAN written. False when one
// is missing or earlier than the one before.
bool StampsInOrder(const TraceRow& r, int64_t sent_ns, std::array<int64_t, 8>* way) {
  if (r.fields < 8) return false;
  *way = {sent_ns, r.ns[1], r.ns[2], r.ns[3], r.ns[4], r.ns[5], r.ns[6], r.ns[0]};
  for (size_t i = 1; i < way->size(); ++i) {
    if ((*way)[i] <= 0 || (*way)[i] < (*way)[i - 1]) return false;
  }
  return true;
}

double Ms(int64_t ns) { return static_cast<double>(ns) * 1e-6; }

void AddRow(const TraceRow& r, int64_t sent_ns, LatencyBreakdown* out) {
  out->e2e_ms.push_back(Ms(r.ns[0] - sent_ns));
  std::array<int64_t, 8> way;
  if (!StampsInOrder(r, sent_ns, &way)) {
    ++out->incomplete;
    return;
  }
  for (size_t hop = 0; hop + 1 < way.size(); ++hop) {
    out->hops_ms[hop].push_back(Ms(way[hop + 1] - way[hop]));
  }
  out->hops_ms.back().push_back(Ms(way.back() - way.front()));
}

}  // namespace

LatencyBreakdown ReadLatencyBreakdown(const std::string& mocap_trace,
                                      const std::vector<std::string>& agent_traces) {
  const std::map<uint64_t, int64_t> sent = ReadSent(mocap_trace);
  LatencyBreakdown out;
  for (const std::string& path : agent_traces) {
    std::set<uint64_t> seen;  // the first command acted on per frame
    for (const TraceRow& r : ReadTraceRows(path)) {
      const auto it = sent.find(r.frame);
      if (it == sent.end() || r.ns[0] < it->second || !seen.insert(r.frame).second) continue;
      AddRow(r, it->second, &out);
    }
  }
  return out;
}

}  // namespace haul::bench
