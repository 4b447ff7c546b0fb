// The method comparisons (table1, scalability), the sweep and the SVG plots.
#include "compare.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "haul/bench/cli.h"
#include "haul/common/yaml_config.h"
#include "haul/planner/methods.h"
#include "svg_plot.h"
#include "sweep.h"

namespace haul::bench {
namespace {

const std::string kTable1 = std::string(HAUL_SCENARIO_DIR) + "/exp1_table1.yaml";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Baselines, ReachTheGoalOnExperimentOneAndMpcCGradientIsCollisionFree) {
  const sim::Scenario scenario = sim::LoadScenario(kTable1);
  const auto runs = RunInterleaved(scenario, planner::PlannerMethods(), 1, nullptr);
  ASSERT_EQ(runs.size(), 5u);
  for (const MethodRuns& r : runs) {
    EXPECT_TRUE(r.last_metrics.reached_goal) << r.method;
    EXPECT_LT(r.last_metrics.distance_to_goal_m, 0.01) << r.method;
    ASSERT_EQ(r.solver_total_ms.size(), 1u);
    EXPECT_GT(r.solver_total_ms[0], 0.0) << r.method;
    if (r.method == "mpc-c-g" || r.method == "fg") {
      EXPECT_TRUE(r.last_metrics.collision_free) << r.method;
    }
  }
}

TEST(RunInterleaved, RecordsOneTimePerRepeatForEveryMethod) {
  const sim::Scenario scenario = sim::LoadScenario(kTable1);
  std::vector<std::string> order;
  const auto runs = RunInterleaved(scenario, {"fg", "mpc-p-g"}, 3,
                                   [&](const std::string& line) { order.push_back(line); });
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].solver_total_ms.size(), 3u);
  EXPECT_EQ(runs[1].mapping_total_ms.size(), 3u);
  ASSERT_EQ(order.size(), 6u);
  // Interleaved: fg, mpc-p-g, fg, ...
  EXPECT_NE(order[0].find(" fg: "), std::string::npos) << order[0];
  EXPECT_NE(order[1].find(" mpc-p-g: "), std::string::npos) << order[1];
  EXPECT_NE(order[2].find(" fg: "), std::string::npos) << order[2];
}

TEST(Scalability, RobotCountRepeatsTheFormationAndObstacleCountFollowsThePaperList) {
  const sim::Scenario base = sim::LoadScenario(kTable1);
  const sim::Scenario many = WithRobotCount(base, 10);
  ASSERT_EQ(many.robots.size(), 10u);
  EXPECT_DOUBLE_EQ(many.robots[9].offset_P.x_m, base.robots[1].offset_P.x_m);
  EXPECT_DOUBLE_EQ(many.robots[9].offset_P.y_m, base.robots[1].offset_P.y_m);
  const sim::Scenario seven = WithObstacleCount(base, 7);
  ASSERT_EQ(seven.task.obstacles.size(), 7u);
  EXPECT_DOUBLE_EQ(seven.task.obstacles[0].center_W.x_m, 1.0);
  EXPECT_DOUBLE_EQ(seven.task.obstacles[5].center_W.x_m, 6.0);
  EXPECT_DOUBLE_EQ(seven.task.obstacles[6].center_W.y_m, 0.35);
  EXPECT_EQ(WithObstacleCount(base, 2).task.obstacles.size(), 2u);
}

TEST(Table1Cli, WritesOneObjectPerMethodWithTheRunKeys) {
  const std::string json = ::testing::TempDir() + "/table1.json";
  std::ostringstream out, err;
  ASSERT_EQ(RunCli({"table1", "--scenario", kTable1, "--repeat", "1", "--quiet", "--json", json},
                   out, err),
            0)
      << err.str();
  EXPECT_NE(out.str().find("mpc-c-g / fg = "), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("34.93"), std::string::npos) << "paper column missing";
  const std::string text = ReadFile(json);
  for (const char* method :
       {"\"fg\"", "\"mpc-c-g\"", "\"mpc-c-gf\"", "\"mpc-p-g\"", "\"mpc-p-gf\""}) {
    EXPECT_EQ(Count(text, std::string("\"method\":") + method), 1u) << method;
  }
  for (const char* key : {"\"scenario\":", "\"robots\":", "\"reached_goal\":",
                          "\"distance_to_goal_m\":", "\"avg_deviation_m\":", "\"path\":",
                          "\"solve_time_ms\":", "\"collision_free\":", "\"min_clearance_m\":"}) {
    EXPECT_EQ(Count(text, key), 5u) << key;
  }
}

TEST(ScalabilityCli, WritesTablesJsonAndBothPlots) {
  const std::string dir = ::testing::TempDir();
  std::ostringstream out, err;
  ASSERT_EQ(RunCli({"scalability", "--scenario", kTable1, "--robots", "4,16", "--obstacles", "1,7",
                    "--repeat", "1", "--quiet", "--svg-dir", dir, "--json", dir + "/scal.json"},
                   out, err),
            0)
      << err.str();
  EXPECT_NE(out.str().find("against robots"), std::string::npos);
  EXPECT_NE(out.str().find("against obstacles"), std::string::npos);
  EXPECT_EQ(Count(ReadFile(dir + "/scal.json"), "\"method\":"), 12u);  // 4 cells x 3 methods
  const std::string svg = ReadFile(dir + "/fig4_time_vs_obstacles.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find(">mpc-c-g</text>"), std::string::npos);
  EXPECT_NE(svg.find(">obstacles</text>"), std::string::npos);
  std::ostringstream out2, err2;
  EXPECT_EQ(RunCli({"scalability", "--obstacles", "0"}, out2, err2), 2);
  EXPECT_NE(err2.str().find("--obstacles: expected a whole number in 1..1e+08, got '0'"), std::string::npos)
      << err2.str();
}

TEST(Sweep, TinyGridReturnsTheKnownBestEntry) {
  // Ignoring the obstacles (sigma 1000) cannot be collision-free on Experiment 1, so of the
  // two obstacle weights only 0.1 passes, and of the two passing terminal sigmas the ranking
  // by distance to goal keeps the stiffer one.
  const std::string grid = ::testing::TempDir() + "/grid.yaml";
  std::ofstream(grid) << "scenario: " << kTable1 << "\n"
                      << "criteria: {max_distance_to_goal_m: 0.06, max_time_ms: 10000}\n"
                      << "rank_by: distance_to_goal\n"
                      << "methods:\n"
                      << "  fg: {obstacle_sigma: [1000, 0.1], terminal_sigma: [0.001]}\n"
                      << "  mpc-p-g: {w_obstacle: [1.0]}\n";
  const SweepResult r = RunSweepFile(grid, nullptr);
  ASSERT_EQ(r.entries.size(), 3u);
  ASSERT_EQ(r.best.count("fg"), 1u);
  const SweepEntry& best = r.entries[r.best.at("fg")];
  EXPECT_DOUBLE_EQ(best.parameters.at("obstacle_sigma"), 0.1);
  EXPECT_TRUE(best.passed);
  EXPECT_FALSE(r.entries[0].passed);  // obstacle_sigma 1000
  EXPECT_FALSE(r.entries[0].collision_free);
}

TEST(Sweep, BadGridNamesTheField) {
  const std::string grid = ::testing::TempDir() + "/bad_grid.yaml";
  std::ofstream(grid) << "scenario: " << kTable1 << "\nmethods:\n  fg: {obstacle_sgma: [1]}\n";
  try {
    RunSweepFile(grid, nullptr);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(grid + ": methods.fg.obstacle_sgma: unknown key", 0), 0u)
        << e.what();
  }
  std::ofstream(grid) << "scenario: " << kTable1 << "\nmethods:\n  mpc-z: {}\n";
  try {
    RunSweepFile(grid, nullptr);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(grid + ": methods.mpc-z: unknown key", 0), 0u)
        << e.what();
  }
}

// Issue 19, D5: a grid is run in full, so one that cannot finish is refused before it starts,
// and its values are bounded like every number of a file.
TEST(Sweep, GridsThatCannotFinishAndHugeValuesAreRefused) {
  const std::string grid = ::testing::TempDir() + "/huge_grid.yaml";
  auto error = [&](const std::string& fg) {
    std::ofstream(grid) << "scenario: " << kTable1 << "\nmethods:\n  fg: " << fg << "\n";
    try {
      RunSweepFile(grid, nullptr);
    } catch (const ConfigError& e) {
      return std::string(e.what()).substr(grid.size());
    }
    return std::string("(no error)");
  };
  const std::string ten = "[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]";
  EXPECT_EQ(error("{state_sigma: " + ten + ", obstacle_sigma: " + ten + ", tolerance: " + ten +
                  ", terminal_sigma: " + ten + ", control_sigma: [1, 2]}"),
            ": methods.fg: the grid has 20000 points; expected 1..10000 (missions per method)");
  EXPECT_EQ(error("{state_sigma: [1e308]}"),
            ": methods.fg.state_sigma[0]: expected 1e-12..1e+12, got 1e+308");
}

TEST(SvgPlot, RejectsMismatchedSeriesAndNonPositiveLogValues) {
  PlotSpec spec;
  spec.title = "t";
  spec.series = {{"a", {1, 2}, {1}}};
  EXPECT_THROW(RenderSvg(spec), std::invalid_argument);
  spec.series = {{"a", {1, 2}, {1, 0}}};
  spec.log_y = true;
  try {
    RenderSvg(spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "plot 't': series 'a' point 1 is not positive on a log axis");
  }
  spec.log_y = false;
  const std::string svg = RenderSvg(spec);
  EXPECT_EQ(Count(svg, "<circle"), 2u);
  EXPECT_EQ(Count(svg, "<polyline"), 1u);
}

}  // namespace
}  // namespace haul::bench
