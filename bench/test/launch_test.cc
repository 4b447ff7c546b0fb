// haul-launch's report maths: ground truth parsing, run metrics and end-to-end latency.
#include "haul/bench/launch.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "launch_report.h"
#include "launch_truth.h"
#include "map_svg.h"

namespace haul::bench {
namespace {

TeamConfig TwoRobotTeam() {
  return ParseTeamConfig(R"(
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 0, y_m: 0.5}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 7, mocap_body: r7, formation: {x_m: 0, y_m: -0.5}, can: {left_node_id: 3, right_node_id: 4}}
planner: {goal: [2, 0, 0], goal_tolerance_m: 0.01, system_radius_m: 0.5}
obstacles: [{x_m: 1, y_m: 1.0, radius_m: 0.1}]
)",
                         "team.yaml");
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kHeader =
    "t_s,payload_x_m,payload_y_m,payload_yaw_rad,r1_x_m,r1_y_m,r1_yaw_rad,r1_left_radps,"
    "r1_right_radps,r7_x_m,r7_y_m,r7_yaw_rad,r7_left_radps,r7_right_radps\n";

TEST(LoadTruth, ReadsRobotsByIdAndNamesABadCell) {
  const TeamConfig team = TwoRobotTeam();
  const std::string good = WriteTemp("truth.csv", std::string(kHeader) +
                                                      "0,0,0,0,0,0.5,0,0,0,0,-0.5,0,0,0\n"
                                                      "1,1,0.1,0,1,0.6,0,0,0,1,-0.4,0,0,0\n"
                                                      "2,2,0");  // cut short by the stop
  const auto truth = LoadTruth(good, team);
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_DOUBLE_EQ(truth[1].robots_W[1].y_m, -0.4);  // r7
  const std::string bad =
      WriteTemp("bad.csv", std::string(kHeader) + "0,0,0,0,0,0.5,0,0,0,zz,-0.5,0,0,0\n");
  try {
    LoadTruth(bad, team);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), bad + ": line 2, column 10: expected a number, got 'zz'");
  }
  const std::string missing = WriteTemp("missing.csv", "t_s,payload_x_m\n");
  try {
    LoadTruth(missing, team);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": no column 'payload_y_m'");
  }
}

TEST(ComputeRunMetrics, MeasuresGoalDeviationClearanceAndInterRobotError) {
  const TeamConfig team = TwoRobotTeam();
  std::vector<TruthSample> truth;
  for (int k = 0; k <= 20; ++k) {
    const double x = 0.1 * k;
    const double bump = (k == 10) ? 0.2 : 0.0;  // one sample 0.2 m off the initial path
    // Robot 7 drifts 1 cm away from robot 1 at the end.
    const double drift = (k == 20) ? 0.01 : 0.0;
    truth.push_back({0.5 * k, {x, bump, 0.0}, {{x, 0.5 + bump, 0.0}, {x, -0.5 + bump - drift, 0}}});
  }
  const RunMetrics m = ComputeRunMetrics(team, truth);
  EXPECT_TRUE(m.reached_goal);
  EXPECT_NEAR(m.distance_to_goal_m, 0.0, 1e-12);
  EXPECT_NEAR(m.avg_deviation_m, 0.2 / 21.0, 1e-12);
  EXPECT_NEAR(m.max_inter_robot_error_m, 0.01, 1e-12);
  // Closest approach to the obstacle at (1, 1): the sample (1, 0.2) -> 0.8 m, minus 0.1 + 0.5.
  EXPECT_NEAR(m.min_clearance_m, 0.2, 1e-9);
  EXPECT_TRUE(m.collision_free);
  EXPECT_NEAR(m.duration_s, 10.0, 1e-12);
  truth.back().payload_W.x_m = 1.9;  // 10 cm short
  EXPECT_FALSE(ComputeRunMetrics(team, truth).reached_goal);
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Issue 16: the paths picture shows the team every 5 s: the payload's outline (the robots' hull,
// closed) and each robot's footprint, besides the tracks and the obstacle with its safety disc.
TEST(PathsSvg, ShowsTheOutlineAndTheFootprintsEveryFiveSeconds) {
  const TeamConfig team = TwoRobotTeam();
  internal::RunOutcome r;
  r.scenario = "s";
  for (int k = 0; k <= 24; ++k) {  // 12 s at 2 Hz
    const double x = 0.1 * k;
    r.truth.push_back({0.5 * k, {x, 0, 0}, {{x, 0.5, 0}, {x, -0.5, 0}}});
  }
  const std::string svg = internal::PathsSvg(team, r);
  EXPECT_EQ(Count(svg, "payload outline"), 1u) << "one legend entry";
  EXPECT_EQ(Count(svg, "stroke=\"#d62728\" stroke-width=\"1\""), 4u) << "t = 0, 5, 10 and the end";
  // Footprints: 2 robots x 4 snapshots, of their wheel separation; the obstacle: 2 circles.
  EXPECT_EQ(Count(svg, "fill=\"#bbbbbb\""), 8u);
  EXPECT_EQ(Count(svg, "<circle"), 8u + 2u + 2u) << "footprints, obstacle and disc, start and goal";
}

TEST(LatencyBreakdown, JoinsFramesSentWithTheFirstCanWriteForThem) {
  const std::string mocap =
      WriteTemp("mocap.csv", "frame_number,send_wall_ns\n1,1000000\n2,9000000\n");
  const std::string a1 =
      WriteTemp("a1.csv", "frame_number,can_write_wall_ns\n1,3000000\n1,4000000\n");
  const std::string a2 = WriteTemp("a2.csv", "frame_number,can_write_wall_ns\n2,10500000\n3,1\n");
  const LatencyBreakdown b = ReadLatencyBreakdown(mocap, {a1, a2});
  ASSERT_EQ(b.e2e_ms.size(), 2u);
  EXPECT_DOUBLE_EQ(b.e2e_ms[0], 2.0);
  EXPECT_DOUBLE_EQ(b.e2e_ms[1], 1.5);
  EXPECT_EQ(b.incomplete, 2u);  // rows without the stamps: no hops
  EXPECT_TRUE(b.hops_ms[0].empty());
}

TEST(LatencyBreakdown, SplitsEachCommandIntoItsHopsWhichSumToTheTotal) {
  const std::string mocap = WriteTemp("mocap2.csv", "frame_number,send_wall_ns\n5,1000000\n");
  // CAN written 9.0 ms; bridge received 1.1, wrote 1.2, planner received 1.5, tick 4.0,
  // command written 4.3, agent received 5.0. A second row for frame 5 is a later step.
  const std::string agent = WriteTemp(
      "a3.csv",
      "frame_number,can_write_wall_ns,frame_received_ns,frame_written_ns,planner_received_ns,"
      "tick_start_ns,command_written_ns,agent_received_ns\n"
      "5,9000000,1100000,1200000,1500000,4000000,4300000,5000000\n"
      "5,29000000,1100000,1200000,1500000,4000000,4300000,25000000\n");
  const LatencyBreakdown b = ReadLatencyBreakdown(mocap, {agent});
  EXPECT_EQ(b.incomplete, 0u);
  const double want[] = {0.1, 0.1, 0.3, 2.5, 0.3, 0.7, 4.0, 8.0};
  ASSERT_EQ(kLatencyHops.size(), 8u);
  for (size_t h = 0; h < kLatencyHops.size(); ++h) {
    ASSERT_EQ(b.hops_ms[h].size(), 1u) << kLatencyHops[h];
    EXPECT_NEAR(b.hops_ms[h][0], want[h], 1e-9) << kLatencyHops[h];
  }
  ASSERT_EQ(b.e2e_ms.size(), 1u);
  EXPECT_NEAR(b.e2e_ms[0], 8.0, 1e-9);
}

TEST(LatencyBreakdown, AMissingOrOutOfOrderStampLeavesTheCommandOutOfTheHops) {
  const std::string mocap =
      WriteTemp("mocap3.csv", "frame_number,send_wall_ns\n5,1000000\n6,1000000\n");
  const std::string agent = WriteTemp(
      "a4.csv",
      "h\n5,9000000,1100000,1200000,1500000,4000000,0,5000000\n"  // no command_written stamp
      "6,9000000,1100000,1200000,1500000,4000000,3900000,5000000\n");  // written before the tick
  const LatencyBreakdown b = ReadLatencyBreakdown(mocap, {agent});
  EXPECT_EQ(b.incomplete, 2u);
  EXPECT_TRUE(b.hops_ms.back().empty());
  EXPECT_EQ(b.e2e_ms.size(), 2u);
}

TEST(LaunchCli, MissingFlagsAndUnknownFlagsExitWithTwo) {
  std::ostringstream out, err;
  EXPECT_EQ(Launch({"--config", "t.yaml"}, out, err), 2);
  EXPECT_NE(err.str().find("--scenario SIM.yaml is required"), std::string::npos) << err.str();
  std::ostringstream out2, err2;
  EXPECT_EQ(Launch({"--bogus"}, out2, err2), 2);
  EXPECT_NE(err2.str().find("unknown flag '--bogus'"), std::string::npos);
  std::ostringstream out3, err3;
  EXPECT_EQ(Launch({"--config", "/nonexistent/team.yaml", "--scenario", "s", "--out", "/tmp/x"},
                   out3, err3),
            2);
  EXPECT_NE(err3.str().find("/nonexistent/team.yaml: cannot open file"), std::string::npos);
}

TEST(LaunchCli, RefusesRos2PosesItCannotSimulate) {
  const std::string team = WriteTemp("ros2_mocap_team.yaml", R"(
payload: {mocap_body: payload}
mocap: {input: ros2}
robots:
  - {id: 1, mocap_body: r1, formation: auto, interface: ros2, ros_namespace: tb3_1}
planner: {goal: [2, 0, 0]}
)");
  std::ostringstream out, err;
  EXPECT_EQ(
      Launch({"--config", team, "--scenario", "s", "--out", ::testing::TempDir() + "/x"}, out, err),
      2);
  EXPECT_NE(err.str().find(team + ": mocap.input: haul-sim streams NatNet for haul-mocap-bridge; "
                                  "a run needs mocap.input bridge, got ros2"),
            std::string::npos)
      << err.str();
}

TEST(MapSvg, DrawsEveryPathCircleAndMarker) {
  MapSpec spec;
  spec.title = "t";
  spec.paths = {{"payload", {{0, 0}, {1, 1}}, "red", 2.0, true}};
  spec.circles = {{{0.5, 0.5}, 0.2, "none", "grey", true}};
  spec.markers = {{"goal", {1, 1}, "black"}};
  const std::string svg = RenderMapSvg(spec);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">payload</text>"), std::string::npos);
  EXPECT_NE(svg.find(">goal</text>"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_THROW(RenderMapSvg(MapSpec{}), std::invalid_argument);
}

}  // namespace
}  // namespace haul::bench
