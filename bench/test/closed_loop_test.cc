// haul-bench closed-loop: its table, its verdict and its flags (the runs themselves are
// haul-launch's, tested in bench_launch_test and the e2e tests).
#include "closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "haul/bench/cli.h"
#include "run_cli.h"
#include "haul/bench/launch.h"
#include "haul/common/se2.h"
#include "haul/common/team_config.h"
#include "haul/sim/plant_scenario.h"
#include "scenes.h"

namespace haul::bench {
namespace {

ClosedLoopRun MakeRun(const std::string& method, bool reached, double goal, double deviation,
                  double ire, std::vector<double> solves = {1.0}) {
  ClosedLoopRun r;
  r.method = method;
  r.metrics.reached_goal = reached;
  r.metrics.distance_to_goal_m = goal;
  r.metrics.avg_deviation_m = deviation;
  r.metrics.max_inter_robot_error_m = ire;
  r.metrics.mean_inter_robot_error_m = ire / 2;
  r.metrics.min_clearance_m = std::numeric_limits<double>::infinity();
  r.solve_ms = std::move(solves);
  return r;
}

// The row of `method` in a table.
std::string Row(const std::string& table, const std::string& method) {
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(method + " ", 0) == 0) return line;
  }
  return "";
}

TEST(ClosedLoopTable, MediansOverTheRunsThatArrivedLargestErrorOverAll) {
  const std::vector<ClosedLoopRun> runs = {
      MakeRun("fg", true, 0.004, 0.001, 0.002, {0.1, 0.2}), MakeRun("mpc-p-g", true, 0.010, 0.003, 0.004),
      MakeRun("fg", true, 0.006, 0.003, 0.003, {0.3}),      MakeRun("mpc-p-g", false, 0.9, 0.5, 0.7),
      MakeRun("fg", true, 0.008, 0.002, 0.001, {0.4, 0.5})};
  const std::string t = ClosedLoopTable({"fg", "mpc-p-g"}, runs, "");
  const std::string fg = Row(t, "fg"), mpc = Row(t, "mpc-p-g");
  EXPECT_NE(fg.find("  3/3  "), std::string::npos) << fg;
  EXPECT_NE(fg.find(" 0.0060 "), std::string::npos) << fg;  // median goal
  EXPECT_NE(fg.find(" 0.0020 "), std::string::npos) << fg;  // median deviation
  EXPECT_NE(fg.find(" 0.3000 / "), std::string::npos) << fg;  // median of 5 solves
  EXPECT_NE(mpc.find("  1/2  "), std::string::npos) << mpc;
  EXPECT_NE(mpc.find(" 0.0100 "), std::string::npos) << mpc;  // only the run that arrived
  EXPECT_NE(mpc.find(" 0.7000 "), std::string::npos) << mpc;  // largest IRE: every run
  EXPECT_EQ(t.find("paper"), std::string::npos) << t;
}

TEST(ClosedLoopTable, ThePapersTableThreeStandsBesideOursForExperimentTwo) {
  const std::vector<ClosedLoopRun> runs = {MakeRun("fg", true, 0.004, 0.001, 0.002),
                                           MakeRun("mpc-c-gf", true, 0.01, 0.01, 0.01)};
  const std::string t = ClosedLoopTable({"fg", "mpc-c-gf"}, runs, "exp2");
  EXPECT_NE(Row(t, "fg").find("0.015      0.016     5.824   0.017"), std::string::npos) << t;
  EXPECT_NE(Row(t, "mpc-c-gf").find("0.017      0.050     5.825   0.026"), std::string::npos)
      << t;
}

TEST(ClosedLoopVerdict, NamesTheBestMethodAndJudgesFgAgainstThePaper) {
  std::vector<ClosedLoopRun> runs = {MakeRun("fg", true, 0.004, 0.001, 0.002),
                                     MakeRun("mpc-c-g", true, 0.003, 0.02, 0.001)};
  std::string v = ClosedLoopVerdict({"fg", "mpc-c-g"}, runs, "exp2");
  EXPECT_NE(v.find("avg deviation:         fg (0.0010 m)"), std::string::npos) << v;
  EXPECT_NE(v.find("max inter-robot error: mpc-c-g (0.0010 m)"), std::string::npos) << v;
  EXPECT_NE(v.find("distance to goal:      mpc-c-g (0.0030 m)"), std::string::npos) << v;
  EXPECT_NE(v.find("deviation 0.0010 under 0.015"), std::string::npos) << v;
  runs[0].metrics.distance_to_goal_m = 0.02;
  v = ClosedLoopVerdict({"fg", "mpc-c-g"}, runs, "exp2");
  EXPECT_NE(v.find("goal 0.0200 NOT under 0.017"), std::string::npos) << v;
  runs = {MakeRun("fg", false, 1, 1, 1)};
  v = ClosedLoopVerdict({"fg"}, runs, "");
  EXPECT_NE(v.find("none reached the goal"), std::string::npos) << v;
}

// haul-bench with closed-loop handed in, as its main does.
cli_testing::Outcome Cli(const std::vector<std::string>& args) {
  return cli_testing::Cli(args, {{"closed-loop", "the methods through the team", ClosedLoop,
                              ClosedLoopUsage}});
}

TEST(ClosedLoopCommand, BadFlagsAreUsageErrorsNamingTheFlagAndValue) {
  cli_testing::Outcome o = Cli({"closed-loop", "--scenario", "s.yaml", "--out", "/tmp/x"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--config"), std::string::npos) << o.err;
  o = Cli({"closed-loop", "--config", "t.yaml", "--scenario", "s.yaml", "--out", "/tmp/x",
           "--methods", "rrt"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("rrt"), std::string::npos) << o.err;
  o = Cli({"closed-loop", "--config", "t.yaml", "--scenario", "s.yaml", "--out", "/tmp/x",
           "--paper", "exp9"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--paper"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("exp9"), std::string::npos) << o.err;
  o = Cli({"closed-loop", "--config", "t.yaml", "--scenario", "s.yaml", "--out", "/tmp/x",
           "--seeds", "0"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--seeds"), std::string::npos) << o.err;
}

TEST(ClosedLoopCommand, HelpListsItBesideTheOfflineCommands) {
  const cli_testing::Outcome o = Cli({"--help"});
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.out.find("  closed-loop  the methods through the team"), std::string::npos);
  EXPECT_NE(o.out.find("--paper NAME"), std::string::npos) << o.out;
}

TEST(LaunchFlags, SimSeedMustBePositive) {
  std::ostringstream out, err;
  EXPECT_EQ(Launch({"--config", "t.yaml", "--scenario", "s.yaml", "--out", "/tmp/x",
                    "--sim-seed", "0"}, out, err), 2);
  EXPECT_NE(err.str().find("--sim-seed"), std::string::npos) << err.str();
}

TEST(ExperimentTwoFiles, HaveThePapersTeamTaskAndGazeboRates) {
  const std::string dir = std::string(HAUL_SOURCE_DIR) + "/sim/scenarios/";
  const TeamConfig team = LoadTeamConfig(dir + "exp2_team.yaml");
  ASSERT_EQ(team.robots.size(), 4u);
  for (const RobotConfig& r : team.robots) {
    ASSERT_TRUE(r.formation_m.has_value());
    EXPECT_DOUBLE_EQ(std::abs(r.formation_m->x_m), 1.0);
    EXPECT_DOUBLE_EQ(std::abs(r.formation_m->y_m), 1.0);
  }
  EXPECT_DOUBLE_EQ(team.planner.goal.x_m, 5.0);
  EXPECT_DOUBLE_EQ(team.planner.goal.y_m, 3.0);
  EXPECT_TRUE(team.obstacles.empty());
  const sim::PlantScenario plant = sim::LoadPlantScenario(dir + "exp2_gazebo.yaml", team);
  EXPECT_DOUBLE_EQ(plant.mocap.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(plant.mocap.position_noise_m, 0.0);
  // The diff-drive plugin's 1 m/s^2 at the rim, in motor turns/s^2 (gear ratio 1).
  const double rim_accel = plant.motors.vel_ramp_rev_s2 * 2.0 * kPi *
                           team.robots[0].wheel_radius_m / team.robots[0].gear_ratio;
  EXPECT_NEAR(rim_accel, 1.0, 0.01);
}

TEST(UTrapTeamFile, IsTheScenesUTrapWithItsRobotsAndObstacles) {
  const TeamConfig team =
      LoadTeamConfig(std::string(HAUL_SOURCE_DIR) + "/sim/scenarios/u_trap_team.yaml");
  const sim::Scenario scene = MakeScene({"u-trap", 4, 1000});
  ASSERT_EQ(team.obstacles.size(), scene.task.obstacles.size());
  for (size_t i = 0; i < team.obstacles.size(); ++i) {
    EXPECT_NEAR(team.obstacles[i].x_m, scene.task.obstacles[i].center_W.x_m, 1e-4) << i;
    EXPECT_NEAR(team.obstacles[i].y_m, scene.task.obstacles[i].center_W.y_m, 1e-4) << i;
    EXPECT_NEAR(team.obstacles[i].radius_m, scene.task.obstacles[i].radius_m, 1e-4) << i;
  }
  ASSERT_EQ(team.robots.size(), scene.robots.size());
  for (size_t i = 0; i < team.robots.size(); ++i) {
    EXPECT_NEAR(team.robots[i].formation_m->x_m, scene.robots[i].offset_P.x_m, 1e-4) << i;
    EXPECT_NEAR(team.robots[i].formation_m->y_m, scene.robots[i].offset_P.y_m, 1e-4) << i;
  }
  EXPECT_NEAR(team.planner.system_radius_m, scene.planner.problem.system_radius_m, 0.005);
}

}  // namespace
}  // namespace haul::bench
