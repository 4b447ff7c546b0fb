#pragma once
// Mission scenarios read from YAML (format: bench/scenarios/README.md).
//
// A scenario holds everything one offline mission needs: the task (start, goal, steps,
// obstacles), the team (formation offsets and wheel parameters), the planner's noise preset and
// overrides, the kinematic simulation's options and the receding-horizon loop's settings.
// Loading rejects unknown keys and names the bad field in every error:
//   exp1.yaml: obstacles[2].radius: expected a non-negative number, got -1

#include <string>
#include <vector>

#include "haul/common/schema.h"
#include "haul/planner/formation.h"
#include "haul/planner/planner.h"
#include "haul/planner/problem.h"
#include "haul/sim/team_sim.h"

namespace haul::sim {

enum class LoopMode {
  kStep,        // the paper's loop: one re-plan per waypoint, executing U_k for Ts
  kContinuous,  // re-plan every tick_s from the measured pose, horizon shrinking to the goal
};
std::string_view LoopModeName(LoopMode mode);
LoopMode LoopModeFromName(std::string_view name);  // throws std::invalid_argument

struct LoopOptions {
  LoopMode mode = LoopMode::kStep;
  double tick_s = 1.0;              // continuous mode only
  double goal_tolerance_m = 0.005;  // the mission stops once the centroid is this close
  // Re-plans allowed after the horizon has reached the terminal step, while the goal is not
  // yet within tolerance (each is a one-step horizon to the goal).
  int max_extra_steps = 20;
};

struct Scenario {
  std::string name;
  planner::Task task;
  planner::Preset preset = planner::Preset::kPaperTable;
  planner::FactorGraphOptions planner;  // the preset, then the file's overrides
  std::vector<planner::RobotSpec> robots;
  double system_radius_m = 0.5;  // the file's value; the bubble also covers the robots
  double robot_radius_m = 0.0;
  // fg also keeps every robot's disc off the obstacles and may turn the team to fit; the
  // planner's bubble is then the payload's disc (system_radius_m) and clearance is judged on it
  // and on every robot's disc (ProblemOptions::robot_offsets_P).
  bool footprints = false;
  TeamSimOptions sim;
  LoopOptions loop;
};

// Radius of the disc around the centroid that covers the payload and every robot.
double BubbleRadius(double system_radius_m, double robot_radius_m,
                    const std::vector<planner::RobotSpec>& robots);

// Throws haul::ConfigError naming the file, the key path and the bad value.
// Empty when an offline run of `scenario` can finish; else why not, e.g. "the mission would take
// steps * time_step_s / loop.tick_s = 3.6e+07 replans; expected 1..1e+06 replans" (also for
// more than 1e8 simulation steps). The loaders check it; so must whoever changes a loaded
// scenario (haul-bench --steps, --loop).
std::string MissionCostError(const Scenario& scenario);

Scenario LoadScenario(const std::string& file_path);
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name);

// The offline scenario file's schema as documentation rows.
std::vector<FieldDoc> ScenarioFields();

}  // namespace haul::sim
