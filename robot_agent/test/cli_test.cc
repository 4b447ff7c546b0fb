#include "cli.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/robot_agent/agent.h"

#include "runner.h"

namespace haul::agent {
namespace {

// The UsageError's message; "" when the command line was read.
std::string ErrorOf(const std::vector<std::string>& args) {
  CliOptions o;
  try {
    ParseCli(args, &o);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(AgentCli, ParsesTheRunAndDryRunForms) {
  CliOptions o;
  ASSERT_TRUE(ParseCli({"--config", "t.yaml", "--robot", "3", "--can", "unixbus:sim"}, &o));
  EXPECT_EQ(o.config_file, "t.yaml");
  EXPECT_EQ(o.robot_id, 3u);
  EXPECT_EQ(o.can_bus, "unixbus:sim");
  EXPECT_FALSE(o.dry_run);
  EXPECT_EQ(o.trace_file, "");
  CliOptions t;
  ASSERT_TRUE(ParseCli({"--config", "t.yaml", "--robot", "3", "--trace", "/tmp/a.csv"}, &t));
  EXPECT_EQ(t.trace_file, "/tmp/a.csv");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1", "--trace"}),
            "--trace: missing value (FILE)");
  CliOptions d;
  ASSERT_TRUE(
      ParseCli({"--config", "t.yaml", "--robot", "1", "--dry-run", "--twist", "0.1,-0.5"}, &d));
  EXPECT_TRUE(d.dry_run);
  EXPECT_DOUBLE_EQ(d.twist.linear_mps, 0.1);
  EXPECT_DOUBLE_EQ(d.twist.angular_radps, -0.5);
  CliOptions s;
  ASSERT_TRUE(ParseCli({"--config", "t.yaml", "--robot", "2", "--stop-motors"}, &s));
  EXPECT_TRUE(s.stop_motors);
  EXPECT_FALSE(s.dry_run);
  CliOptions h;
  EXPECT_FALSE(ParseCli({"--help"}, &h));
  EXPECT_FALSE(ParseCli({"--robot", "x", "-h"}, &h)) << "--help: nothing is checked";
}

TEST(AgentCli, BadFlagsAndValuesAreNamed) {
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1", "--fast"}), "unknown flag '--fast'");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "x"}),
            "--robot: expected a whole number in 1..65535, got 'x'");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "65536"}),
            "--robot: expected a whole number in 1..65535, got '65536'");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1.5"}),
            "--robot: expected a whole number in 1..65535, got '1.5'");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot"}), "--robot: missing value (ID)");
  EXPECT_EQ(ErrorOf({"--robot", "1"}), "--config FILE is required");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml"}), "--robot ID is required");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1", "--can", ""}),
            "--can: expected BUS, got ''");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1", "--dry-run", "--twist", "0.1"}),
            "--twist: expected V_MPS,W_RADPS (two finite numbers), got '0.1'");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1", "--dry-run", "--twist", "nan,0"}),
            "--twist: expected V_MPS,W_RADPS (two finite numbers), got 'nan,0'");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1", "--dry-run"}),
            "--dry-run and --twist go together");
  EXPECT_EQ(ErrorOf({"--config", "t.yaml", "--robot", "1", "--stop-motors", "--dry-run", "--twist",
                     "0,0"}),
            "--stop-motors and --dry-run exclude each other");
}

TEST(AgentCli, UsageListsEveryFlagAndTheExitStatus) {
  CliOptions o;
  const std::string usage = MakeCliFlags(&o).Usage();
  EXPECT_EQ(
      usage.rfind("usage: haul-agent --config FILE --robot ID [--can BUS] [--trace FILE] "
                  "[--counters FILE]\n",
                  0),
      0u)
      << usage;
  for (const char* flag : {"--config FILE", "--robot ID", "--can BUS", "--trace FILE",
                           "--counters FILE", "--dry-run",
                           "--twist V_MPS,W_RADPS", "--stop-motors", "--help"}) {
    EXPECT_NE(usage.find(std::string("  ") + flag + " "), std::string::npos) << flag;
  }
  EXPECT_NE(usage.find("Exit status: 0 after SIGINT/SIGTERM"), std::string::npos);
}

CliOptions DryRun(const std::string& twist, uint32_t robot = 1) {
  CliOptions o;
  EXPECT_TRUE(ParseCli({"--config", HAUL_TEAM_FILE, "--robot", std::to_string(robot), "--can",
                        "can0", "--dry-run", "--twist", twist},
                       &o));
  return o;
}

TEST(AgentDryRun, PrintsSteadyStateFramesInCandumpLogFormat) {
  std::ostringstream out, err;
  // 0.1 m/s straight: 0.1 / 0.033 rad/s at each wheel = 0.48229 rev/s; right motor mirrored.
  ASSERT_EQ(RunDryRun(DryRun("0.1,0"), out, err), 0) << err.str();
  EXPECT_EQ(out.str(),
            "(0.000000) can0 02D#6AEEF63E00000000\n"
            "(0.000000) can0 04D#6AEEF6BE00000000\n");
}

TEST(AgentDryRun, RejectsATwistTheAgentWouldRejectAndAnUnknownRobot) {
  std::ostringstream out, err;
  EXPECT_EQ(RunDryRun(DryRun("0.5,0"), out, err), 2);
  EXPECT_EQ(err.str(),
            "haul-agent: --twist: twist.linear_mps 0.500 is outside +-0.260 (max_linear_mps)\n");
  std::ostringstream out1, err1;
  EXPECT_EQ(RunDryRun(DryRun("0,1e300"), out1, err1), 2);
  EXPECT_EQ(err1.str(),
            "haul-agent: --twist: twist.angular_radps 1e+300 is outside +-1.820 "
            "(max_angular_radps)\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(RunDryRun(DryRun("0,0", 9), out2, err2), 2);
  EXPECT_EQ(err2.str(), std::string("haul-agent: --robot 9: no such robot in ") + HAUL_TEAM_FILE +
                            " (ids: 1, 2, 3, 4)\n");
}

TEST(AgentDryRun, RefusesARobotThatHasItsOwnRos2Driver) {
  const std::string team = ::testing::TempDir() + "/ros2_robot_team.yaml";
  std::ofstream(team) << "payload: {mocap_body: payload}\n"
                         "robots:\n"
                         "  - {id: 3, mocap_body: r3, formation: auto, interface: ros2,\n"
                         "     ros_namespace: tb3_3}\n"
                         "planner: {goal: [1, 0, 0]}\n";
  CliOptions o;
  ASSERT_TRUE(ParseCli({"--config", team, "--robot", "3", "--dry-run", "--twist", "0,0"}, &o));
  std::ostringstream out, err;
  EXPECT_EQ(RunDryRun(o, out, err), 2);
  EXPECT_EQ(err.str(), "haul-agent: --robot 3: robot 3 has interface ros2 in " + team +
                           " (its own ROS 2 base driver drives it, not haul-agent)\n");
}

TEST(AgentDryRun, UnknownBusTransportIsNamedWithTheFlag) {
  CliOptions o;
  ASSERT_TRUE(ParseCli(
      {"--config", HAUL_TEAM_FILE, "--robot", "1", "--can", "udp:x", "--dry-run", "--twist", "0,0"},
      &o));
  std::ostringstream out, err;
  EXPECT_EQ(RunDryRun(o, out, err), 2);
  EXPECT_EQ(err.str(),
            "haul-agent: --can: CAN bus 'udp:x': unknown transport 'udp' (expected "
            "socketcan:IFACE or unixbus:NAME)\n");
}

// --stop-motors on a real (userspace) bus: another node hears zero speed then idle for both
// axes, three times.
TEST(AgentStopMotors, SendsZeroSpeedAndIdleToBothAxesOnTheRobotsBus) {
  char dir[] = "/tmp/haul-stop-motors.XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  setenv("HAUL_UNIXBUS_DIR", dir, 1);
  const std::unique_ptr<can::CanBus> listener = can::OpenCanBus("unixbus:stop");
  CliOptions o;
  ASSERT_TRUE(ParseCli(
      {"--config", HAUL_TEAM_FILE, "--robot", "2", "--can", "unixbus:stop", "--stop-motors"}, &o));
  // Read while it sends: a unix datagram socket queues only a few frames.
  std::vector<can::CanFrame> heard;
  std::thread reader([&] {
    can::CanFrame f;
    while (listener->Receive(&f, 300) == can::ReceiveResult::kFrame) heard.push_back(f);
  });
  std::ostringstream out, err;
  const int status = RunStopMotors(o, out, err);
  reader.join();
  ASSERT_EQ(status, 0) << err.str();
  EXPECT_EQ(out.str(),
            "haul-agent[2]: --stop-motors: zero speed and idle sent to nodes 3 and 4 on "
            "unixbus:stop (0 of 12 frames refused)\n");
  RobotConfig robot2;
  robot2.can.left_node_id = 3;
  robot2.can.right_node_id = 4;
  std::vector<can::CanFrame> want;
  for (int round = 0; round < 3; ++round) {
    for (const can::CanFrame& s : Agent::StopFrames(robot2)) want.push_back(s);
  }
  EXPECT_EQ(heard, want);
  unsetenv("HAUL_UNIXBUS_DIR");
  std::system((std::string("rm -rf ") + dir).c_str());
}

}  // namespace
}  // namespace haul::agent
