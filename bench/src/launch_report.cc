// haul-launch's report (launch_report.h).
#include "launch_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "haul/sim/metrics.h"
#include "haul/common/json_writer.h"
#include "latency_svg.h"
#include "map_svg.h"

namespace haul::bench::internal {
namespace {

void WriteStats(JsonWriter* w, const char* key, const std::vector<double>& v) {
  const sim::TimeStats t = sim::Summarize(v);
  w->Key(key).BeginObject().Key("median").Number(v.empty() ? NAN : t.median_ms);
  w->Key("p90").Number(v.empty() ? NAN : t.p90_ms).Key("p99").Number(v.empty() ? NAN : t.p99_ms);
  w->Key("max").Number(v.empty() ? NAN : t.max_ms).Key("total").Number(t.total_ms).EndObject();
}

// latency_breakdown_ms: {HOP: {median, p90, p99, max, total}} for each of kLatencyHops, then
// how many commands it covers and how many traced commands lacked a stamp.
void WriteBreakdown(JsonWriter* w, const LatencyBreakdown& b) {
  w->Key("latency_breakdown_ms").BeginObject();
  for (size_t h = 0; h < kLatencyHops.size(); ++h) WriteStats(w, kLatencyHops[h], b.hops_ms[h]);
  w->EndObject();
  w->Key("latency_breakdown_samples").Integer(static_cast<long long>(b.hops_ms.back().size()));
  w->Key("latency_breakdown_incomplete").Integer(static_cast<long long>(b.incomplete));
}

}  // namespace

std::string MetricsJson(const TeamConfig& team, const RunOutcome& r) {
  const RunMetrics& m = r.metrics;
  JsonWriter w;
  w.BeginObject().Key("scenario").String(r.scenario).Key("method").String(r.method);
  w.Key("robots").Integer(static_cast<long long>(team.robots.size()));
  w.Key("obstacles").Integer(static_cast<long long>(team.obstacles.size()));
  w.Key("steps").Integer(team.planner.steps).Key("reached_goal").Bool(m.reached_goal);
  w.Key("distance_to_goal_m").Number(m.distance_to_goal_m);
  w.Key("avg_deviation_m").Number(m.avg_deviation_m);
  w.Key("max_inter_robot_error_m").Number(m.max_inter_robot_error_m);
  w.Key("mean_inter_robot_error_m").Number(m.mean_inter_robot_error_m);
  w.Key("path_length_m").Number(m.path_length_m).Key("min_clearance_m").Number(m.min_clearance_m);
  w.Key("collision_free").Bool(m.collision_free);
  w.Key("solves").Integer(static_cast<long long>(r.solve_ms.size()));
  WriteStats(&w, "solve_time_ms", r.solve_ms);
  WriteStats(&w, "tick_time_ms", r.tick_ms);
  WriteStats(&w, "e2e_latency_ms", r.e2e_ms);
  w.Key("e2e_samples").Integer(static_cast<long long>(r.e2e_ms.size()));
  WriteBreakdown(&w, r.latency);
  w.Key("duration_s").Number(m.duration_s).Key("bus").String(r.bus);
  w.Key("planner_exit_code").Integer(r.planner_exit).Key("any_process_crashed").Bool(r.any_crashed);
  w.Key("processes").BeginArray();
  for (const Child& c : r.processes) {
    w.BeginObject().Key("name").String(c.name).Key("outcome").String(c.Describe());
    w.Key("instance").Integer(c.instance).Key("crashed").Bool(c.Crashed());
    w.Key("cpu_s").Number(c.cpu_s).Key("cpu_percent_of_one_core").Number(c.CpuPercent());
    w.EndObject();
  }
  w.EndArray().Key("path").BeginArray();
  for (size_t k = 0; k < r.truth.size(); k += 5) {  // every 5th sample (10 Hz at 50 Hz truth)
    const Pose2& X = r.truth[k].payload_W;
    w.BeginArray().Number(X.x_m).Number(X.y_m).Number(X.yaw_rad).EndArray();
  }
  w.EndArray().EndObject();
  return w.str() + "\n";
}

namespace {

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x_m - o.x_m) * (b.y_m - o.y_m) - (a.y_m - o.y_m) * (b.x_m - o.x_m);
}

// The convex hull of `p`, counter-clockwise, closed (the first point again at the end):
// Andrew's monotone chain.
std::vector<Vec2> ClosedHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x_m < b.x_m || (a.x_m == b.x_m && a.y_m < b.y_m);
  });
  if (p.size() < 3) return p;
  std::vector<Vec2> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k);  // ends with the first point
  return hull;
}

// Every kSnapshotS of the run: the payload's outline (the hull of the robots under it) and each
// robot's footprint (a disc of its wheel separation), so the picture shows the team, not only
// its tracks.
void AddSnapshots(const TeamConfig& team, const std::vector<TruthSample>& truth, MapSpec* spec) {
  constexpr double kSnapshotS = 5.0;
  double next_s = truth.empty() ? 0.0 : truth.front().t_s;
  for (const TruthSample& s : truth) {
    if (s.t_s < next_s && &s != &truth.back()) continue;
    next_s = s.t_s + kSnapshotS;
    std::vector<Vec2> robots;
    for (size_t i = 0; i < s.robots_W.size() && i < team.robots.size(); ++i) {
      robots.push_back(Position(s.robots_W[i]));
      spec->circles.push_back({robots.back(), team.robots[i].wheel_separation_m / 2.0,
                               "#bbbbbb", "#777777", false});
    }
    const bool first = spec->paths.empty() || spec->paths.back().name != "payload outline";
    spec->paths.push_back({"payload outline", ClosedHull(robots), "#d62728", 1.0, first});
  }
}

}  // namespace

std::string LatencyPicture(const RunOutcome& r) {
  return LatencySvg("haul run " + r.scenario + " on " + r.bus +
                        ": latency from a mocap packet to the CAN frame, hop by hop",
                    r.latency);
}

std::string PathsSvg(const TeamConfig& team, const RunOutcome& r) {
  static const char* kColors[] = {"#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd",
                                  "#8c564b", "#e377c2", "#17becf", "#7f7f7f"};
  MapSpec spec;
  spec.title = "haul run " + r.scenario + ": payload and robots, outline and footprints every 5 s";
  MapPath payload{"payload", {}, "#d62728", 2.5, true};
  std::vector<MapPath> robots;
  for (size_t i = 0; i < team.robots.size(); ++i) {
    robots.push_back(
        {"robot " + std::to_string(team.robots[i].id), {}, kColors[i % 8], 1.0, i < 8});
  }
  for (const TruthSample& s : r.truth) {
    payload.points.push_back(Position(s.payload_W));
    for (size_t i = 0; i < robots.size(); ++i) robots[i].points.push_back(Position(s.robots_W[i]));
  }
  for (const MapPath& p : robots) spec.paths.push_back(p);
  spec.paths.push_back(payload);
  AddSnapshots(team, r.truth, &spec);
  const double bubble = team.planner.system_radius_m;
  for (const Obstacle& o : team.obstacles) {
    spec.circles.push_back({{o.x_m, o.y_m}, o.radius_m + bubble, "none", "#999999", true});
    spec.circles.push_back({{o.x_m, o.y_m}, o.radius_m, "#444444", "#444444", false});
  }
  spec.markers.push_back({"start", Position(r.truth.front().payload_W), "#d62728"});
  spec.markers.push_back({"goal", Position(team.planner.goal), "#000000"});
  return RenderMapSvg(spec);
}

std::string SummaryTable(const RunOutcome& r) {
  const RunMetrics& m = r.metrics;
  char b[2048];
  // The same estimators as metrics.json (sim::Summarize).
  const sim::TimeStats solve = sim::Summarize(r.solve_ms), e2e = sim::Summarize(r.e2e_ms);
  std::snprintf(b, sizeof(b),
                "run %s on %s, method %s\n"
                "  reached goal                %s\n"
                "  distance to goal (m)        %.4f\n"
                "  avg deviation (m)           %.4f\n"
                "  max inter-robot error (m)   %.4f\n"
                "  path length (m)             %.3f\n"
                "  min clearance (m)           %.3f\n"
                "  collision free              %s\n"
                "  duration (s)                %.1f\n"
                "  solve ms median / p99       %.4f / %.4f (%zu solves)\n"
                "  e2e latency ms median / p99 %.3f / %.3f (%zu samples)\n"
                "  planner exit                %d\n",
                r.scenario.c_str(), r.bus.c_str(), r.method.c_str(), m.reached_goal ? "yes" : "no",
                m.distance_to_goal_m, m.avg_deviation_m, m.max_inter_robot_error_m, m.path_length_m,
                m.min_clearance_m, m.collision_free ? "yes" : "no", m.duration_s,
                solve.median_ms, solve.p99_ms, r.solve_ms.size(), e2e.median_ms, e2e.p99_ms,
                r.e2e_ms.size(), r.planner_exit);
  std::string t = b;
  t += "  latency hops ms median      ";
  for (size_t h = 0; h + 1 < kLatencyHops.size(); ++h) {
    if (r.latency.hops_ms[h].empty()) {
      std::snprintf(b, sizeof(b), "%s%s n/a", h == 0 ? "" : ", ", kLatencyHops[h]);
    } else {
      std::snprintf(b, sizeof(b), "%s%s %.3f", h == 0 ? "" : ", ", kLatencyHops[h],
                    sim::Summarize(r.latency.hops_ms[h]).median_ms);
    }
    t += b;
  }
  t += "\n";
  for (const Child& c : r.processes) {
    std::snprintf(b, sizeof(b), ", CPU %.1f%% of one core", c.CpuPercent());
    t += "  process " + c.name + ": " + c.Describe() + (c.cpu_s >= 0 ? b : "") +
         (c.Crashed() ? "  CRASHED" : "") + "\n";
  }
  return t;
}

std::string Stem(const std::string& path) {
  std::string base = path.substr(path.find_last_of('/') + 1);
  return base.substr(0, base.find('.'));
}

}  // namespace haul::bench::internal
