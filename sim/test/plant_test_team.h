#pragma once
// A small team config for the plant tests: two robots, ids 1 and 7, nodes 1..4.

#include <string>

#include "haul/common/team_config.h"

namespace haul::sim {

inline TeamConfig TwoRobots(bool auto_formation = false) {
  const std::string second = auto_formation ? "auto" : "{x_m: -1, y_m: 0.5}";
  return ParseTeamConfig(
      "payload: {mocap_body: payload}\n"
      "robots:\n"
      "  - {id: 1, mocap_body: robot1, formation: {x_m: 1, y_m: 0.5},\n"
      "     can: {left_node_id: 1, right_node_id: 2}}\n"
      "  - {id: 7, mocap_body: robot7, formation: " +
          second +
          ",\n"
          "     can: {left_node_id: 3, right_node_id: 4}}\n"
          "planner: {goal: [3, 0, 0]}\n"
          "obstacles: [{x_m: 1.5, y_m: 0.2, radius_m: 0.1}]\n",
      "team.yaml");
}

}  // namespace haul::sim
