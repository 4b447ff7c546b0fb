#include "report.h"

#include <cstdio>

#include "haul/common/json_writer.h"

namespace haul::bench {
namespace {

void WriteTimes(JsonWriter* w, const char* key, const sim::TimeStats& t) {
  w->Key(key).BeginObject();
  w->Key("median").Number(t.median_ms).Key("p90").Number(t.p90_ms);
  w->Key("max").Number(t.max_ms).Key("total").Number(t.total_ms);
  w->EndObject();
}

std::string Row(const char* name, const std::string& value) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), "  %-28s %s\n", name, value.c_str());
  return buffer;
}

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::string Times(const sim::TimeStats& t) {
  return Fixed(t.median_ms, 4) + " / " + Fixed(t.p90_ms, 4) + " / " + Fixed(t.max_ms, 4) + " / " +
         Fixed(t.total_ms, 3);
}

}  // namespace

std::string MetricsJson(const Report& r) {
  const sim::Metrics& m = r.metrics;
  JsonWriter w;
  w.BeginObject();
  w.Key("scenario").String(r.scenario.name).Key("method").String(r.method);
  w.Key("preset").String(std::string(planner::PresetName(r.scenario.preset)));
  w.Key("loop").String(std::string(sim::LoopModeName(r.scenario.loop.mode)));
  w.Key("robots").Integer(static_cast<long long>(r.scenario.robots.size()));
  w.Key("obstacles").Integer(static_cast<long long>(r.scenario.task.obstacles.size()));
  w.Key("steps").Integer(r.scenario.task.steps);
  w.Key("reached_goal").Bool(m.reached_goal);
  w.Key("distance_to_goal_m").Number(m.distance_to_goal_m);
  w.Key("avg_deviation_m").Number(m.avg_deviation_m);
  w.Key("max_inter_robot_error_m").Number(m.max_inter_robot_error_m);
  w.Key("mean_inter_robot_error_m").Number(m.mean_inter_robot_error_m);
  w.Key("path_length_m").Number(m.path_length_m);
  w.Key("min_clearance_m").Number(m.min_clearance_m);
  w.Key("collision_free").Bool(m.collision_free);
  w.Key("solves").Integer(m.solves);
  WriteTimes(&w, "solve_time_ms", m.solve_time);
  WriteTimes(&w, "setup_time_ms", m.setup_time);
  const sim::Metrics::Breakdown& b = m.solve_breakdown;
  w.Key("solve_breakdown_ms_mean").BeginObject().Key("setup").Number(b.setup_ms);
  w.Key("preprocess").Number(b.preprocess_ms).Key("evaluation").Number(b.evaluation_ms);
  w.Key("linear_solve").Number(b.linear_solve_ms).Key("other").Number(b.other_ms);
  w.Key("iterations").Number(b.iterations).EndObject();
  w.Key("mapping_time_ms").Number(m.mapping_time_ms);
  w.Key("reset_time_ms").Number(m.reset_time_ms);
  w.Key("sim_time_s").Number(m.sim_time_s);
  w.Key("path").BeginArray();
  for (const Pose2& X : r.result.path_W) {
    w.BeginArray().Number(X.x_m).Number(X.y_m).Number(X.yaw_rad).EndArray();
  }
  w.EndArray();
  w.EndObject();
  return w.str() + "\n";
}

namespace {

// "setup 0.002 + preprocess 0.010 + evaluation ... ms, 3.1 iterations"; the solver's part
// only when it gives one (the MPC baselines' NLopt does not).
std::string BreakdownText(const sim::Metrics::Breakdown& b) {
  char text[256];
  if (b.preprocess_ms + b.evaluation_ms + b.linear_solve_ms + b.other_ms <= 0.0) {
    std::snprintf(text, sizeof(text), "setup %.4f ms (the solver gives no breakdown), %.1f iterations",
                  b.setup_ms, b.iterations);
  } else {
    std::snprintf(text, sizeof(text),
                  "setup %.4f + preprocess %.4f + evaluation %.4f + linear solve %.4f + other "
                  "%.4f ms, %.1f iterations",
                  b.setup_ms, b.preprocess_ms, b.evaluation_ms, b.linear_solve_ms, b.other_ms,
                  b.iterations);
  }
  return text;
}

}  // namespace

std::string MetricsTable(const Report& r) {
  const sim::Metrics& m = r.metrics;
  std::string t = "mission " + r.scenario.name + " (method " + r.method + ", preset " +
                  std::string(planner::PresetName(r.scenario.preset)) + ", " +
                  std::to_string(r.scenario.robots.size()) + " robots, " +
                  std::to_string(r.scenario.task.obstacles.size()) +
                  " obstacles, N = " + std::to_string(r.scenario.task.steps) + ")\n";
  t += Row("reached goal", m.reached_goal ? "yes" : "no");
  t += Row("distance to goal (m)", Fixed(m.distance_to_goal_m, 5));
  t += Row("avg deviation (m)", Fixed(m.avg_deviation_m, 4));
  t += Row("max inter-robot error (m)", Fixed(m.max_inter_robot_error_m, 6));
  t += Row("mean inter-robot error (m)", Fixed(m.mean_inter_robot_error_m, 6));
  t += Row("path length (m)", Fixed(m.path_length_m, 4));
  t += Row("min clearance (m)",
           r.scenario.task.obstacles.empty() ? "n/a (no obstacles)" : Fixed(m.min_clearance_m, 4));
  t += Row("collision free", m.collision_free ? "yes" : "no");
  t += Row("solves", std::to_string(m.solves));
  t += Row("solve ms med/p90/max/total", Times(m.solve_time));
  t += Row("setup ms med/p90/max/total", Times(m.setup_time));
  t += Row("per solve, mean", BreakdownText(m.solve_breakdown));
  t += Row("mapping total (ms)", Fixed(m.mapping_time_ms, 4));
  t += Row("reset/reference (ms)", Fixed(m.reset_time_ms, 4));
  t += Row("simulated time (s)", Fixed(m.sim_time_s, 1));
  return t;
}

}  // namespace haul::bench
