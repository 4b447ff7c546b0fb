// Scenario files: what loads, and bad files rejected with messages that name the field.
#include "haul/sim/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "haul/common/yaml_config.h"

namespace haul::sim {
namespace {

const char* const kMinimal = R"(start: [0, 0, 0]
goal: [3, 0, 0]
steps: 10
preset: paper-table
formation: [{x_m: 0.3, y_m: 0.3}, {x_m: -0.3, y_m: -0.3}]
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "s.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scenario, MinimalFileGetsPresetAndDefaults) {
  const Scenario s = ParseScenario(kMinimal, "s.yaml");
  EXPECT_EQ(s.name, "s.yaml");
  EXPECT_EQ(s.task.steps, 10);
  EXPECT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.preset, planner::Preset::kPaperTable);
  EXPECT_EQ(s.planner.solver.function_tolerance, 1e-2);
  EXPECT_EQ(s.planner.problem.time_step_s, 8.0);
  EXPECT_EQ(s.planner.problem.system_radius_m, 0.5);  // both robots fit in the 0.5 m bubble
  EXPECT_FALSE(s.sim.disturbance.has_value());
  EXPECT_EQ(s.loop.mode, LoopMode::kStep);
}

TEST(Scenario, FootprintsMakeTheBubbleThePayloadsDiscAndGiveThePlannerTheRobots) {
  const Scenario bubble = ParseScenario(std::string(kMinimal) + "robot_radius_m: 0.4\n", "s.yaml");
  EXPECT_FALSE(bubble.footprints);
  EXPECT_NEAR(bubble.planner.problem.system_radius_m, std::hypot(0.3, 0.3) + 0.4, 1e-12);
  EXPECT_TRUE(bubble.planner.problem.robot_offsets_P.empty());
  const Scenario s = ParseScenario(
      std::string(kMinimal) + "robot_radius_m: 0.4\nsystem_radius_m: 0.2\nfootprints: true\n",
      "s.yaml");
  EXPECT_TRUE(s.footprints);
  EXPECT_EQ(s.planner.problem.system_radius_m, 0.2);
  EXPECT_EQ(s.planner.problem.robot_radius_m, 0.4);
  ASSERT_EQ(s.planner.problem.robot_offsets_P.size(), 2u);
  EXPECT_EQ(s.planner.problem.robot_offsets_P[1].x_m, -0.3);
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "footprints: maybe\n").find("footprints"),
            std::string::npos);
}

TEST(Scenario, ReadsEveryOptionalSection) {
  const Scenario s = ParseScenario(std::string(kMinimal) + R"(name: full
obstacles: [{x_m: 1, y_m: 0.5, radius_m: 0.1}, {x_m: 2, y_m: -1}]
disturbance: {time_s: 30, dx_m: 0.0, dy_m: 0.4}
robot: {wheel_radius_m: 0.05, wheel_separation_m: 0.3, max_wheel_speed_radps: 10}
robot_radius_m: 0.3
solver: {max_iterations: 50, linear_solver: dense_qr, time_budget_s: 0.01, threads: 2}
noise: {state: [1, 1, 0.1], obstacle: 0.2}
sim: {dt_s: 0.01, motor_time_constant_s: 0.2, wheel_speed_noise_radps: 0.1, seed: 9}
loop: {mode: continuous, tick_s: 2, goal_tolerance_m: 0.002, max_extra_steps: 5}
route_around_obstacles: false
max_penalty_rounds: 0
)",
                                   "s.yaml");
  EXPECT_EQ(s.name, "full");
  ASSERT_EQ(s.task.obstacles.size(), 2u);
  EXPECT_EQ(s.task.obstacles[0].radius_m, 0.1);
  EXPECT_EQ(s.task.obstacles[1].radius_m, 0.0);  // a point obstacle
  EXPECT_EQ(s.sim.disturbance->shift_W.y_m, 0.4);
  EXPECT_EQ(s.robots[1].wheel_radius_m, 0.05);
  EXPECT_NEAR(s.planner.problem.system_radius_m, std::hypot(0.3, 0.3) + 0.3, 1e-12);
  EXPECT_NEAR(s.planner.problem.max_speed_mps, 0.5, 1e-12);
  EXPECT_EQ(s.planner.solver.linear_solver, planner::LinearSolver::kDenseQr);
  EXPECT_EQ(s.planner.solver.num_threads, 2);
  EXPECT_EQ(s.planner.problem.noise.state[2], 0.1);
  EXPECT_EQ(s.planner.problem.noise.obstacle, 0.2);
  EXPECT_EQ(s.sim.seed, 9u);
  EXPECT_EQ(s.loop.mode, LoopMode::kContinuous);
  EXPECT_EQ(s.loop.max_extra_steps, 5);
  EXPECT_FALSE(s.planner.problem.route_around_obstacles);
  EXPECT_EQ(s.planner.problem.max_penalty_rounds, 0);
}

TEST(Scenario, RejectsUnknownKeysNamingThem) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "stpes: 4\n").rfind("s.yaml: stpes: unknown key", 0),
            0u);
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "obstacles: [{x_m: 1, y_m: 2, r: 3}]\n")
                .rfind("s.yaml: obstacles[0].r: unknown key", 0),
            0u);
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "sim: {dt: 0.1}\n").rfind("s.yaml: sim.dt: unknown key", 0),
      0u);
}

// kMinimal with the line of top-level `key` replaced by `line` (removed when `line` is empty).
std::string WithLine(const std::string& key, const std::string& line) {
  std::string text = kMinimal;
  const size_t at = text.find(key + ":");
  const size_t end = text.find('\n', at) + 1;
  return text.replace(at, end - at, line.empty() ? "" : line + "\n");
}

struct BadFile {
  std::string text;
  std::string expected_error;  // a prefix of the message
};

TEST(Scenario, RejectsBadFilesNamingTheField) {
  const std::string base = kMinimal;
  const BadFile cases[] = {
      {WithLine("start", ""), "s.yaml: start: missing required key"},
      {WithLine("start", "start: [0, 0]"), "s.yaml: start: expected a list of 3 numbers"},
      {WithLine("steps", "steps: 0"), "s.yaml: steps: expected 1..10000 steps, got 0"},
      {WithLine("preset", "preset: paper"),
       "s.yaml: preset: unknown preset 'paper' (known: paper-table, reference-code)"},
      {WithLine("formation", "formation: []"),
       "s.yaml: formation: expected at least one robot, got an empty list"},
      {WithLine("formation", "formation: [{x_m: 0}]"),
       "s.yaml: formation[0].y_m: missing required key"},
      {base + "obstacles: [{x_m: 1, y_m: 2, radius_m: -1}]\n",
       "s.yaml: obstacles[0].radius_m: expected 0..100 m, got -1"},
      {base + "disturbance: {dx_m: 0.4}\n", "s.yaml: disturbance.time_s: missing required key"},
      {base + "time_step_s: 0\n", "s.yaml: time_step_s: expected 0.001..3600 s, got 0"},
      {base + "solver: {linear_solver: cholmod}\n",
       "s.yaml: solver.linear_solver: unknown linear solver 'cholmod' (known: "
       "sparse_normal_cholesky, sparse_normal_cholesky_eigen, dense_normal_cholesky, dense_qr)"},
      {base + "noise: {motion: [1, 0, 1]}\n",
       "s.yaml: noise.motion[1]: expected 1e-09..1e+06, got 0"},
      {base + "loop: {mode: fast}\n",
       "s.yaml: loop.mode: expected one of step, continuous, got fast"},
      {base + "max_penalty_rounds: -1\n",
       "s.yaml: max_penalty_rounds: expected 0..20 rounds, got -1"},
      {base + "robot: {wheel_radius_m: -0.03}\n",
       "s.yaml: robot.wheel_radius_m: expected 0.001..1 m, got -0.03"},
  };
  for (const BadFile& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_EQ(error.substr(0, c.expected_error.size()), c.expected_error) << c.text;
  }
}

// Issue 19, D5: values haul-bench could not finish (or overflowed on) are refused at load.
TEST(Scenario, ExtremeValuesAreRefusedWithUnitAndShortValue) {
  const std::string base = kMinimal;
  EXPECT_EQ(ErrorOf(base + "sim: {dt_s: 1e-12}\n"),
            "s.yaml: sim.dt_s: expected 0.0001..1 s, got 1e-12");
  EXPECT_EQ(ErrorOf(base + "obstacles: [{x_m: 1e6, y_m: 0}]\n"),
            "s.yaml: obstacles[0].x_m: expected -1000..1000 m, got 1e+06");
  EXPECT_EQ(ErrorOf(base + "obstacles: [{x_m: 1e308, y_m: 0}]\n"),
            "s.yaml: obstacles[0].x_m: expected -1000..1000 m, got 1e+308");
  EXPECT_EQ(ErrorOf(base + "loop: {mode: continuous, tick_s: 1e-9}\n"),
            "s.yaml: loop.tick_s: expected 0.0001..3600 s, got 1e-09");
  EXPECT_EQ(ErrorOf(base + "time_step_s: 3600\nloop: {mode: continuous, tick_s: 0.001}\n"),
            "s.yaml: loop.tick_s: the mission would take steps * time_step_s / loop.tick_s = "
            "3.6e+07 replans; expected 1..1e+06 replans");
  EXPECT_EQ(ErrorOf(base + "time_step_s: 3600\nsim: {dt_s: 0.0001}\n"),
            "s.yaml: sim.dt_s: the mission would take steps * time_step_s / sim.dt_s = 3.6e+08 "
            "simulation steps; expected 1..1e+08 (simulation steps)");
}

TEST(Scenario, LoopModeNamesRoundTrip) {
  for (const LoopMode m : {LoopMode::kStep, LoopMode::kContinuous}) {
    EXPECT_EQ(LoopModeFromName(LoopModeName(m)), m);
  }
}

TEST(Scenario, ShippedFilesLoad) {
  for (const char* file : {"exp1_paper_sim.yaml", "exp2_gazebo.yaml",
                           "exp3_hardware_disturbance.yaml", "exp1_reference_code.yaml"}) {
    EXPECT_NO_THROW(LoadScenario(std::string(HAUL_SCENARIO_DIR) + "/" + file)) << file;
  }
  const Scenario e1 = LoadScenario(std::string(HAUL_SCENARIO_DIR) + "/exp1_paper_sim.yaml");
  EXPECT_EQ(e1.task.obstacles.size(), 5u);
  EXPECT_EQ(e1.robots.size(), 4u);
  EXPECT_NEAR(e1.planner.problem.system_radius_m + e1.planner.problem.safety_margin_m, 0.75, 1e-12);
}

}  // namespace
}  // namespace haul::sim
