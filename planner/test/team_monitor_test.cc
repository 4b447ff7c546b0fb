#include "team_monitor.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace haul::planner {
namespace {

constexpr int64_t kS = 1000000000;

const char* kMixed = R"(
team_name: mixed
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 0.5, y_m: 0}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: r2, formation: {x_m: -0.5, y_m: 0}, interface: ros2, ros_namespace: tb3_2}
planner: {goal: [1, 0, 0]}
)";

std::string Screen(const TeamMonitor& m, int64_t now_ns) {
  std::string text;
  for (const std::string& line : m.Render(now_ns, 1700000000 * kS)) {
    EXPECT_LE(line.size(), kMonitorWidth) << line;
    text += line + "\n";
  }
  return text;
}

std::string LineOf(const std::string& screen, const std::string& start) {
  size_t at = screen.find("\n" + start);
  if (at == std::string::npos) return "";
  at += 1;
  return screen.substr(at, screen.find('\n', at) - at);
}

TEST(TeamMonitor, ShowsNothingHeardBeforeAnyMessage) {
  const TeamConfig config = ParseTeamConfig(kMixed, "team.yaml");
  const TeamMonitor m(config, 7);
  const std::string s = Screen(m, 10 * kS);
  EXPECT_NE(s.find("haul-monitor: team mixed, 2 robots, DDS domain 7, 22:13:20 UTC"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("PLAN     no PlanStatus yet"), std::string::npos) << s;
  EXPECT_NE(s.find("MOCAP    bridge haul/mocap_frame: no frame yet"), std::string::npos) << s;
  EXPECT_NE(LineOf(s, "    1 haul  unheard").size(), 0u) << s;
  EXPECT_NE(LineOf(s, "    2 ros2  no odom").size(), 0u) << s;
}

TEST(TeamMonitor, ShowsPlanPayloadMocapAndEveryRobot) {
  const TeamConfig config = ParseTeamConfig(kMixed, "team.yaml");
  TeamMonitor m(config, 0);
  msg::PlanStatus plan;
  plan.step = 3;
  plan.total_steps = 20;
  plan.distance_to_goal_m = 0.75;
  plan.solve_time_ms = 0.25;
  plan.tick_time_ms = 0.5;
  plan.iterations = 4;
  plan.termination = msg::PlanTermination::kConverged;
  plan.measured_pose = {0.25, -0.125, 0.5};
  plan.mocap_frame_number = 1234;
  plan.detail = "running: formation ok";
  m.OnPlan(plan, 10 * kS);
  // 100 frames a second for a second, with frames 50..52 lost.
  for (uint64_t f = 1; f <= 103; ++f) {
    if (f >= 50 && f <= 52) continue;
    m.OnMocap(msg::MocapFrame{f, 0, 0, 0, {}}, 9 * kS + static_cast<int64_t>(f) * kS / 100);
  }
  msg::RobotStatus status;
  status.robot_id = 1;
  status.state = msg::AgentState::kActive;
  status.fault_bits = msg::kFaultCommandStale | msg::kFaultLeftSilent;
  status.left_wheel_radps = 4.25;
  status.right_wheel_radps = -1.5;
  status.command_age_ns = 20000000;
  m.OnStatus(status, 10 * kS);
  msg::RobotCommand command;
  command.robot_id = 1;
  command.mode = msg::RobotMode::kDrive;
  command.twist = {0.125, -0.25};
  m.OnCommand(command, 10 * kS);
  msg::ros2::Twist twist;
  twist.linear.x = 0.1;
  m.OnTwist(2, twist, 10 * kS - 50000000);
  msg::ros2::Odometry odom;
  odom.twist.twist.linear.x = 0.066;  // both wheels at 2 rad/s on r = 0.033
  m.OnOdometry(2, odom, 10 * kS);

  const std::string s = Screen(m, 10 * kS + 100000000);
  EXPECT_NE(s.find("PLAN     running  step 3/20  to goal 0.750 m  solve 0.250 ms  tick 0.500 ms  "
                   "4 iter  converged  0.10 s ago"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("         formation ok"), std::string::npos) << s;
  EXPECT_NE(s.find("PAYLOAD  x +0.2500 m  y -0.1250 m  yaw +0.5000 rad  (mocap frame 1234)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("MOCAP    bridge haul/mocap_frame: 91 Hz, 100 frames, 3 dropped, 0 stalls"),
            std::string::npos)
      << s;
  const std::string r1 = LineOf(s, "    1 haul");
  EXPECT_NE(r1.find("active    cmd_stale,left_silent"), std::string::npos) << r1;
  EXPECT_NE(r1.find("0.020 s   drive +0.125 -0.250"), std::string::npos) << r1;
  EXPECT_NE(r1.find("+4.25 /  -1.50"), std::string::npos) << r1;
  const std::string r2 = LineOf(s, "    2 ros2");
  EXPECT_NE(r2.find("alive     -"), std::string::npos) << r2;
  EXPECT_NE(r2.find("0.150 s   drive +0.100 +0.000"), std::string::npos) << r2;
  EXPECT_NE(r2.find("+2.00 /  +2.00"), std::string::npos) << r2;

  // Two seconds later nothing has come: the robots are stale, the mocap rate is zero.
  const std::string later = Screen(m, 12 * kS);
  EXPECT_NE(LineOf(later, "    1 haul").find("stale,cmd_stale"), std::string::npos) << later;
  EXPECT_NE(LineOf(later, "    2 ros2").find("silent    stale"), std::string::npos) << later;
  EXPECT_NE(later.find("haul/mocap_frame: 0 Hz"), std::string::npos) << later;
}

TEST(TeamMonitor, CountsMocapStallsAndRos2PoseRates) {
  TeamConfig config = ParseTeamConfig(
      std::string(kMixed) + "mocap: {input: ros2, ros_namespace: vrpn}\n", "team.yaml");
  TeamMonitor m(config, 0);
  msg::ros2::PoseStamped pose;
  for (int i = 0; i < 100; ++i) {
    const int64_t t = 10 * kS + i * kS / 100;
    m.OnPose(0, pose, t);
    m.OnPose(1, pose, t);
    if (i % 2 == 0 && (i < 40 || i > 70)) m.OnPose(2, pose, t);  // r2: 50 Hz, a 0.32 s gap
  }
  const std::string s = Screen(m, 11 * kS);
  EXPECT_NE(s.find("MOCAP    ros2 rt/vrpn/<body>/pose: 34 Hz (slowest: r2), 1 stalls > 0.10 s"),
            std::string::npos)
      << s;
  msg::ros2::PoseStamped bad = pose;
  bad.pose.orientation.w = 0.0;  // not a unit quaternion: not counted
  m.OnPose(1, bad, 11 * kS);
  EXPECT_EQ(Screen(m, 11 * kS), s);
}

TEST(FaultNames, NamesEveryBitAndNone) {
  EXPECT_EQ(FaultNames(0), "-");
  EXPECT_EQ(FaultNames(msg::kFaultBadCommand | msg::kFaultCanBus), "can_bus,bad_command");
  EXPECT_EQ(FaultNames(0x7f),
            "cmd_stale,can_bus,left_motor,right_motor,left_silent,right_silent,bad_command");
}

}  // namespace
}  // namespace haul::planner
