// The hard scenes' generator (scenes.h) and `haul-bench scenes`.
#include "scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "haul/bench/cli.h"
#include "run_cli.h"
#include "haul/sim/metrics.h"

namespace haul::bench {
namespace {

double SafetyRadius(const sim::Scenario& s) {
  return s.planner.problem.system_radius_m + s.planner.problem.safety_margin_m;
}

// The discs whose centres lie on the line x = `x` (a wall across the way), sorted by y.
std::vector<planner::Obstacle> OnVerticalLine(const sim::Scenario& s, double x) {
  std::vector<planner::Obstacle> line;
  for (const planner::Obstacle& o : s.task.obstacles) {
    if (std::abs(o.center_W.x_m - x) < 1e-3) line.push_back(o);
  }
  std::sort(line.begin(), line.end(), [](const auto& a, const auto& b) {
    return a.center_W.y_m < b.center_W.y_m;
  });
  return line;
}

// Clear openings (edge to edge) between neighbouring discs of a sorted wall line.
std::vector<double> Openings(const std::vector<planner::Obstacle>& line) {
  std::vector<double> openings;
  for (size_t i = 1; i < line.size(); ++i) {
    const double gap = line[i].center_W.y_m - line[i - 1].center_W.y_m - line[i].radius_m -
                       line[i - 1].radius_m;
    if (gap > 0.0) openings.push_back(gap);
  }
  return openings;
}

TEST(Scenes, TheSameSpecGivesTheSameSceneAndAnotherSeedAnother) {
  for (const std::string& family : SceneFamilies()) {
    EXPECT_EQ(SceneYaml({family, 8, 1000}), SceneYaml({family, 8, 1000})) << family;
    EXPECT_NE(SceneYaml({family, 8, 1000}), SceneYaml({family, 8, 1001})) << family;
  }
}

TEST(Scenes, EveryFamilyAndTeamSizeLoadsWithItsTeamAndObstacles) {
  for (const std::string& family : SceneFamilies()) {
    for (int robots : {4, 8, 16}) {
      const sim::Scenario s = MakeScene({family, robots, 7});
      EXPECT_EQ(s.name, family + "/r" + std::to_string(robots) + "/s7");
      EXPECT_EQ(s.robots.size(), static_cast<size_t>(robots)) << s.name;
      EXPECT_FALSE(s.task.obstacles.empty()) << s.name;
      // The start and the goal are clear of every obstacle's safety disc.
      EXPECT_GT(sim::MinClearance({s.task.start_W}, s.task.obstacles, SafetyRadius(s)), 0.0)
          << s.name;
      EXPECT_GT(sim::MinClearance({s.task.goal_W}, s.task.obstacles, SafetyRadius(s)), 0.0)
          << s.name;
    }
  }
}

TEST(Scenes, UnknownFamilyAndBadTeamSizeAreRefusedByName) {
  try {
    SceneYaml({"maze", 4, 1});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'maze'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wall-gap"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SceneYaml({"wall-gap", 1, 1}), std::invalid_argument);
  EXPECT_THROW(SceneYaml({"wall-gap", 65, 1}), std::invalid_argument);
}

TEST(Scenes, TheWallHasOneGapWiderThanTheSafetyDiscAndNoOther) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const sim::Scenario s = MakeScene({"wall-gap", 4, seed});
    const auto line = OnVerticalLine(s, s.task.obstacles[0].center_W.x_m);
    EXPECT_EQ(line.size(), s.task.obstacles.size());
    const std::vector<double> openings = Openings(line);
    ASSERT_EQ(openings.size(), 1u) << "seed " << seed;
    // The drawn gap is 0.2..0.6 m wider than the safety disc; the kept discs' edges stand up
    // to one spacing (0.3 m) beyond it on each side.
    EXPECT_GE(openings[0], 2.0 * SafetyRadius(s) + 0.2 - 1e-6) << "seed " << seed;
    EXPECT_LE(openings[0], 2.0 * SafetyRadius(s) + 0.6 + 2 * 0.3) << "seed " << seed;
  }
}

TEST(Scenes, TheCorridorFitsTheLineTurnedButNotAcross) {
  for (int robots : {4, 8, 16}) {
    const sim::Scenario s = MakeScene({"corridor-turn", robots, 3});
    double min_y = 1e9, max_y = -1e9, min_x = 1e9, max_x = -1e9;
    for (const planner::RobotSpec& r : s.robots) {
      min_y = std::min(min_y, r.offset_P.y_m), max_y = std::max(max_y, r.offset_P.y_m);
      min_x = std::min(min_x, r.offset_P.x_m), max_x = std::max(max_x, r.offset_P.x_m);
    }
    const double width = max_y - min_y + 2.0 * s.robot_radius_m;   // the footprint, across
    const double depth = max_x - min_x + 2.0 * s.robot_radius_m;   // along
    // The corridor walls: the discs east of the room's wall, in two rows.
    double mouth_x = -1e9;
    for (const auto& o : s.task.obstacles) mouth_x = std::max(mouth_x, o.center_W.x_m);
    std::vector<double> ys;
    for (const auto& o : s.task.obstacles) {
      if (std::abs(o.center_W.x_m - mouth_x) < 1e-3) ys.push_back(o.center_W.y_m);
    }
    ASSERT_EQ(ys.size(), 2u) << s.name;  // the corridor's two walls end at the same x
    const double clear = std::abs(ys[1] - ys[0]) - 2.0 * 0.2;
    EXPECT_LT(clear, width) << s.name;
    EXPECT_GT(clear, depth + 2.0 * s.planner.problem.safety_margin_m) << s.name;
  }
}

TEST(Scenes, ClutterHasItsDensityOfDiscs) {
  const struct {
    const char* family;
    size_t count;
  } kCases[] = {{"clutter-sparse", 3}, {"clutter-medium", 5}, {"clutter-dense", 8}};
  for (const auto& c : kCases) {
    const sim::Scenario s = MakeScene({c.family, 4, 11});
    EXPECT_EQ(s.task.obstacles.size(), c.count) << c.family;
    for (const auto& o : s.task.obstacles) {
      EXPECT_GE(o.radius_m, 0.1);
      EXPECT_LE(o.radius_m, 0.3);
      EXPECT_GE(o.center_W.x_m, 1.0);
      EXPECT_LE(o.center_W.x_m, 6.0);
    }
  }
}

using cli_testing::Cli;
using cli_testing::Outcome;

TEST(ScenesCommand, PrintsARowPerCellAndTheSummaryAndWritesJsonAndMaps) {
  const std::string dir = ::testing::TempDir();
  const Outcome o = Cli({"scenes", "--families", "u-trap", "--robots", "4", "--seeds", "2",
                         "--methods", "fg,mpc-p-g", "--json", dir + "/scenes.json", "--svg-dir",
                         dir, "--quiet"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("     4  detour   fg          2/2"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("     4  straight mpc-p-g"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("summary: success rate"), std::string::npos) << o.out;
  std::ifstream json(dir + "/scenes.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"family\":\"u-trap\""), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"successes\":2"), std::string::npos) << text.str();
  std::ifstream map(dir + "/scenes_u-trap_detour.svg");
  EXPECT_TRUE(map.good());
}

TEST(ScenesCommand, OnlyFgWithFootprintsTurnsTheTeamThroughTheCorridor) {
  const Outcome o = Cli({"scenes", "--families", "corridor-turn", "--robots", "4", "--seeds", "3",
                         "--methods", "fg,mpc-c-g,mpc-p-g", "--references", "detour", "--quiet"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("     4  detour   fg          3/3 "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("     4  detour   mpc-c-g     0/3 "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("     4  detour   mpc-p-g     0/3 "), std::string::npos) << o.out;
}

TEST(ScenesCommand, BadFlagsAreUsageErrorsNamingTheFlagAndValue) {
  Outcome o = Cli({"scenes", "--families", "maze"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--families"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("maze"), std::string::npos) << o.err;
  o = Cli({"scenes", "--references", "bent"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("bent"), std::string::npos) << o.err;
  o = Cli({"scenes", "--robots", "200"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--robots"), std::string::npos) << o.err;
  o = Cli({"scenes", "--methods", "rrt"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("rrt"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace haul::bench
