// Whole offline missions on the paper's scenarios (bench/scenarios).
#include "haul/sim/mission.h"

#include <gtest/gtest.h>

#include <string>

#include "haul/sim/metrics.h"
#include "haul/sim/scenario.h"

namespace haul::sim {
namespace {

Scenario Load(const std::string& file) {
  return LoadScenario(std::string(HAUL_SCENARIO_DIR) + "/" + file);
}

Metrics RunAndMeasure(const Scenario& scenario, MissionResult* out = nullptr) {
  planner::FactorGraphPlanner planner(scenario.planner);
  const MissionResult result = RunMission(scenario, planner);
  if (out != nullptr) *out = result;
  return ComputeMetrics(scenario, result);
}

class EveryScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryScenario, ReachesTheGoalWithinOneCentimetre) {
  for (const LoopMode mode : {LoopMode::kStep, LoopMode::kContinuous}) {
    Scenario scenario = Load(GetParam());
    scenario.loop.mode = mode;
    const Metrics m = RunAndMeasure(scenario);
    EXPECT_TRUE(m.reached_goal) << LoopModeName(mode);
    EXPECT_LT(m.distance_to_goal_m, 0.01) << LoopModeName(mode);
    EXPECT_TRUE(m.collision_free) << LoopModeName(mode);
  }
}

TEST_P(EveryScenario, ReachesTheGoalWithTheReferenceCodePreset) {
  Scenario scenario = Load(GetParam());
  scenario.planner.problem.noise = planner::PresetNoise(planner::Preset::kReferenceCode);
  scenario.planner.solver = planner::PresetSolverOptions(planner::Preset::kReferenceCode);
  const Metrics m = RunAndMeasure(scenario);
  EXPECT_LT(m.distance_to_goal_m, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Paper, EveryScenario,
                         ::testing::Values("exp1_paper_sim.yaml", "exp1_reference_code.yaml",
                                           "exp2_gazebo.yaml", "exp3_hardware_disturbance.yaml"));

TEST(Experiment1, KeepsTheSafetyMarginAtAndBetweenWaypoints) {
  const Scenario scenario = Load("exp1_paper_sim.yaml");
  MissionResult result;
  const Metrics m = RunAndMeasure(scenario, &result);
  const double margin = scenario.planner.problem.safety_margin_m;
  EXPECT_GE(m.min_clearance_m, margin - 1e-3);
  // At the waypoints alone, too (MinClearance of single points).
  for (const Pose2& X : result.path_W) {
    EXPECT_GE(MinClearance({X}, scenario.task.obstacles, scenario.planner.problem.system_radius_m),
              margin - 1e-3);
  }
  EXPECT_EQ(m.solves, 20);  // N re-plans: the paper's loop, ending at the goal
}

TEST(Experiment1, ClearanceHoldsWhenRotatedAndShifted) {
  Scenario scenario = Load("exp1_paper_sim.yaml");
  const Pose2 T{3.0, -7.0, 2.2};
  scenario.task.start_W = Compose(T, scenario.task.start_W);
  scenario.task.goal_W = Compose(T, scenario.task.goal_W);
  for (planner::Obstacle& o : scenario.task.obstacles) o.center_W = TransformPoint(T, o.center_W);
  const Metrics m = RunAndMeasure(scenario);
  EXPECT_GE(m.min_clearance_m, scenario.planner.problem.safety_margin_m - 1e-3);
  EXPECT_LT(m.distance_to_goal_m, 0.01);
}

TEST(Disturbance, PushOfFortyCentimetresMidRunIsRecovered) {
  Scenario scenario = Load("exp2_gazebo.yaml");
  for (const Vec2 push : {Vec2{0.4, 0.0}, Vec2{0.0, -0.4}, Vec2{-0.28, 0.28}}) {
    scenario.sim.disturbance = Disturbance{80.0, push};  // about half way
    MissionResult result;
    const Metrics m = RunAndMeasure(scenario, &result);
    EXPECT_TRUE(m.reached_goal);
    EXPECT_LT(m.distance_to_goal_m, 0.01);
    // The push really happened: some consecutive samples jump by the push plus a step.
    double largest = 0.0;
    for (size_t k = 1; k < result.path_W.size(); ++k) {
      largest =
          std::max(largest, Distance(Position(result.path_W[k]), Position(result.path_W[k - 1])));
    }
    EXPECT_GT(largest, 0.4);
  }
}

TEST(Mission, WheelNoiseAndMotorLagStillReachTheGoal) {
  Scenario scenario = Load("exp1_paper_sim.yaml");
  scenario.sim.motor_time_constant_s = 0.3;
  scenario.sim.wheel_speed_noise_radps = 0.05;
  scenario.sim.seed = 7;
  const Metrics m = RunAndMeasure(scenario);
  EXPECT_TRUE(m.reached_goal);
  EXPECT_LT(m.distance_to_goal_m, 0.01);
  EXPECT_GT(m.max_inter_robot_error_m, 0.0);  // noise strains the formation
  EXPECT_GE(m.max_inter_robot_error_m, m.mean_inter_robot_error_m);
  // ... but does not break it: the pivots wait for the lagging wheels to stop (before that,
  // 2.3 m here: robots that pivoted opposite ways drove off on the lag's tail).
  EXPECT_LT(m.max_inter_robot_error_m, 0.05);
}

TEST(Mission, FootprintClearanceSeesARobotThatTheCentroidsDiscMisses) {
  // A line of two robots 1.2 m apart across the way; a post 0.6 m beside the straight path,
  // clear of the payload's 0.2 m disc but right where the left robot drives.
  Scenario scenario = ParseScenario(R"(start: [0, 0, 0]
goal: [3, 0, 0]
steps: 6
preset: paper-table
system_radius_m: 0.2
robot_radius_m: 0.1
safety_margin_m: 0.0
route_around_obstacles: false
max_penalty_rounds: 0
footprints: true
formation: [{x_m: 0, y_m: 0.6}, {x_m: 0, y_m: -0.6}]
obstacles: [{x_m: 1.5, y_m: 0.6, radius_m: 0.05}]
noise: {obstacle: 1e6}
)", "post.yaml");
  // (An obstacle term a million times weaker than the paper's: the team drives straight on.)
  MissionResult result;
  const Metrics judged = RunAndMeasure(scenario, &result);
  EXPECT_GT(MinClearance(result.path_W, scenario.task.obstacles, 0.2), 0.3);
  EXPECT_LT(judged.min_clearance_m, 0.0);
  EXPECT_FALSE(judged.collision_free);
  EXPECT_GT(result.robots_trace_W.size(), result.robots_W.size());  // traced between re-plans
}

TEST(Mission, StopsAtTheGoalNotAfterAFixedCount) {
  Scenario scenario = Load("exp2_gazebo.yaml");
  scenario.task.start_W = scenario.task.goal_W;
  const Metrics at_goal = RunAndMeasure(scenario);
  EXPECT_EQ(at_goal.solves, 0);
  // A loose terminal prior and a control prior that disagree with the goal: the horizon ends
  // short of the goal, and the loop keeps re-planning one step to it.
  scenario = Load("exp2_gazebo.yaml");
  scenario.planner.problem.noise.terminal = {3.0, 3.0, 3.0};
  scenario.planner.problem.noise.control = {0.002, 0.002, 0.002};
  scenario.sim.disturbance = Disturbance{150.0, {0.0, 0.4}};
  const Metrics late = RunAndMeasure(scenario);
  EXPECT_GT(late.solves, scenario.task.steps);
  EXPECT_LT(late.distance_to_goal_m, 0.01);
}

}  // namespace
}  // namespace haul::sim
