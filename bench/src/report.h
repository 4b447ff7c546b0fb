#pragma once
// Rendering mission metrics as a table (people) and as one JSON object (scripts).
//
// JSON keys (stable; other tools read them): scenario, method, robots, obstacles, steps,
// reached_goal, distance_to_goal_m, avg_deviation_m, max_inter_robot_error_m,
// mean_inter_robot_error_m, path_length_m, min_clearance_m (null without obstacles),
// collision_free, solves, solve_time_ms {median, p90, max, total}, setup_time_ms {...},
// mapping_time_ms, reset_time_ms, sim_time_s, preset, loop, path [[x, y, yaw], ...].

#include <string>

#include "haul/sim/metrics.h"
#include "haul/sim/mission.h"
#include "haul/sim/scenario.h"

namespace haul::bench {

struct Report {
  const sim::Scenario& scenario;
  const std::string& method;
  const sim::MissionResult& result;
  const sim::Metrics& metrics;
};

std::string MetricsJson(const Report& report);
std::string MetricsTable(const Report& report);

}  // namespace haul::bench
