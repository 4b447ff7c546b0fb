#include "haul/common/team_config.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>

#include "haul/common/dds_security.h"
#include "haul/common/yaml_config.h"

namespace haul {
namespace {

const char* kGood = R"(
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 1, y_m: 1}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: r2, formation: auto, can: {left_node_id: 3, right_node_id: 4}}
  - {id: 3, mocap_body: r3, formation: {x_m: -1, y_m: 0}, wheel_radius_m: 0.035,
     can: {left_node_id: 5, right_node_id: 6}}
planner: {goal: [5, 3, 0]}
obstacles: [{x_m: 1, y_m: 2, radius_m: 0.1}]
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseTeamConfig(text, "team.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(TeamConfig, ParsesAGoodFileWithDefaults) {
  const TeamConfig c = ParseTeamConfig(kGood, "cfg/team.yaml");
  ASSERT_EQ(c.robots.size(), 3u);
  EXPECT_TRUE(c.robots[0].formation_m.has_value());
  EXPECT_DOUBLE_EQ(c.robots[0].formation_m->x_m, 1.0);
  EXPECT_FALSE(c.robots[1].formation_m.has_value());  // auto
  EXPECT_DOUBLE_EQ(c.robots[2].wheel_radius_m, 0.035);
  EXPECT_DOUBLE_EQ(c.robots[1].wheel_radius_m, 0.033);  // default
  EXPECT_EQ(c.robots[2].can.interface, "can0");
  EXPECT_DOUBLE_EQ(c.planner.goal.y_m, 3.0);
  EXPECT_EQ(c.planner.steps, 20);
  EXPECT_EQ(c.dds.profiles_file, "cfg/../dds/haul_profiles.xml");
  ASSERT_EQ(c.obstacles.size(), 1u);
  EXPECT_NE(c.FindRobot(3), nullptr);
  EXPECT_EQ(c.FindRobot(9), nullptr);
}

TEST(TeamConfig, ShippedTeamFileLoads) {
  const TeamConfig c = LoadTeamConfig(HAUL_SOURCE_DIR "/deploy/config/team.yaml");
  EXPECT_EQ(c.robots.size(), 4u);
  EXPECT_TRUE(std::ifstream(c.dds.profiles_file).good()) << c.dds.profiles_file;
}

TEST(TeamConfig, DdsParticipantProfileAndSecurityHaveDefaults) {
  const TeamConfig c = ParseTeamConfig(kGood, "cfg/team.yaml");
  EXPECT_EQ(c.dds.participant_profile, "haul_participant");
  EXPECT_FALSE(c.dds.security.enabled);
  EXPECT_EQ(c.dds.security.dir, "cfg/../security");
  const TeamConfig l = ParseTeamConfig(
      Replace(kGood, "payload:",
              "dds: {participant_profile: haul_participant_loopback, security: {dir: /s}}\n"
              "payload:"),
      "team.yaml");
  EXPECT_EQ(l.dds.participant_profile, "haul_participant_loopback");
  EXPECT_EQ(l.dds.security.dir, "/s");
  const dds::ParticipantOptions o = ParticipantOptionsFor(l, dds::AgentRole(3), "a3");
  EXPECT_EQ(o.participant_profile, "haul_participant_loopback");
  EXPECT_EQ(o.name, "a3");
  EXPECT_FALSE(o.security.enabled);
  EXPECT_EQ(o.security.role, "agent-3");
}

// The switch is checked when the file is loaded: a missing shared file is named at once.
TEST(TeamConfig, SecurityOnWithoutItsFilesIsNamed) {
  const std::string text = Replace(
      kGood, "payload:", "dds: {security: {enabled: true, dir: /nonexistent/sec}}\npayload:");
  EXPECT_EQ(ErrorOf(text),
            "team.yaml: dds.security.dir: DDS Security is enabled but "
            "/nonexistent/sec/identity_ca.cert.pem cannot be read (make the folder with "
            "haul-security team; deploy/security/README.md)");
  EXPECT_EQ(ErrorOf(Replace(kGood, "payload:", "dds: {security: {enabled: yes please}}\npayload:")),
            "team.yaml: dds.security.enabled: expected true or false, got yes please");
  EXPECT_NE(ErrorOf(Replace(kGood, "payload:", "dds: {security: {enable: true}}\npayload:"))
                .find("dds.security.enable: unknown key"),
            std::string::npos);
}

TEST(TeamConfig, NegativeWheelRadiusIsNamedWithItsValue) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "wheel_radius_m: 0.035", "wheel_radius_m: -0.03")),
            "team.yaml: robots[2].wheel_radius_m: expected 0.001..1 m, got -0.03");
}

TEST(TeamConfig, NaNIsRejected) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "x_m: -1", "x_m: .nan")),
            "team.yaml: robots[2].formation.x_m: expected -100..100 m, got nan");
}

TEST(TeamConfig, UnknownKeyIsNamed) {
  const std::string e = ErrorOf(Replace(kGood, "wheel_radius_m: 0.035", "wheel_radus_m: 0.035"));
  EXPECT_EQ(e.rfind("team.yaml: robots[2].wheel_radus_m: unknown key (allowed here: id, ", 0), 0u)
      << e;
}

TEST(TeamConfig, WrongTypeIsNamed) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "goal: [5, 3, 0]", "goal: [5, 3]")),
            "team.yaml: planner.goal: expected a list of 3 numbers, got a sequence of 2");
  EXPECT_EQ(ErrorOf(Replace(kGood, "{id: 1,", "{id: one,")),
            "team.yaml: robots[0].id: expected an integer in 1..65535, got one");
  EXPECT_EQ(ErrorOf(Replace(kGood, "formation: auto", "formation: later")),
            "team.yaml: robots[1].formation: expected 'auto' or {x_m: .., y_m: ..}, got later");
}

TEST(TeamConfig, DuplicateRobotIdIsNamed) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "{id: 3,", "{id: 1,")),
            "team.yaml: robots[2].id: duplicate robot id 1 (also robots[0].id)");
}

TEST(TeamConfig, DuplicateKeyIsNamed) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "{id: 3,", "{id: 3, id: 4,")),
            "team.yaml: robots[2].id: duplicate key");
}

TEST(TeamConfig, SharedMocapBodyAndCanNodeAreRejected) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "mocap_body: r3", "mocap_body: r1")),
            "team.yaml: robots[2].mocap_body: mocap body 'r1' is already used by "
            "robots[0].mocap_body");
  EXPECT_EQ(ErrorOf(Replace(kGood, "left_node_id: 5", "left_node_id: 2")),
            "team.yaml: robots[2].can.left_node_id: CAN node id 2 on can0 is already used by "
            "robots[0].can.right_node_id");
  EXPECT_EQ(ErrorOf(Replace(kGood, "left_node_id: 5", "left_node_id: 64")),
            "team.yaml: robots[2].can.left_node_id: expected 0..63, got 64");
}

TEST(TeamConfig, EmptyAndMissingFilesAreNamed) {
  EXPECT_EQ(ErrorOf(""), "team.yaml: file is empty");
  try {
    LoadTeamConfig("/nonexistent/team.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/team.yaml: cannot open file (does it exist and is it readable?)");
  }
}

TEST(TeamConfig, SyntaxErrorIsNamed) {
  const std::string e = ErrorOf("payload: {mocap_body: p\nrobots: [\n");
  EXPECT_EQ(e.rfind("team.yaml: YAML syntax error at line ", 0), 0u) << e;
}

TEST(TeamConfig, MissingRequiredKeyAndNoRobotsAreNamed) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "planner: {goal: [5, 3, 0]}", "planner: {}")),
            "team.yaml: planner.goal: missing required key");
  EXPECT_EQ(ErrorOf("payload: {mocap_body: p}\nrobots: []\nplanner: {goal: [0, 0, 0]}\n"),
            "team.yaml: robots: expected at least one robot, got none");
}

TEST(TeamConfig, UnsafeCommandTimeoutIsRejected) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "wheel_radius_m: 0.035", "cmd_timeout_s: 5")),
            "team.yaml: robots[2].cmd_timeout_s: expected at most 2 s (a robot must stop soon "
            "after commands stop), got 5");
}

TEST(TeamConfig, AgentSettingsHaveDefaultsAndParse) {
  const TeamConfig defaults = ParseTeamConfig(kGood, "team.yaml");
  EXPECT_EQ(defaults.robots[0].can.protocol, CanProtocol::kOdriveCanSimple);
  EXPECT_DOUBLE_EQ(defaults.robots[0].agent.control_rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(defaults.robots[0].agent.stop_ramp_s, 0.25);
  const TeamConfig c = ParseTeamConfig(
      Replace(kGood, "wheel_radius_m: 0.035",
              "agent: {control_rate_hz: 100, stop_ramp_s: 0, idle_timeout_s: 3, "
              "heartbeat_timeout_s: 0.2, start_timeout_s: 1, max_wheel_accel_radps2: 10}"),
      "team.yaml");
  const AgentSettings& a = c.robots[2].agent;
  EXPECT_DOUBLE_EQ(a.control_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(a.stop_ramp_s, 0.0);
  EXPECT_DOUBLE_EQ(a.idle_timeout_s, 3.0);
  EXPECT_DOUBLE_EQ(a.heartbeat_timeout_s, 0.2);
  EXPECT_DOUBLE_EQ(a.start_timeout_s, 1.0);
  EXPECT_DOUBLE_EQ(a.max_wheel_accel_radps2, 10.0);
}

TEST(TeamConfig, CanProtocolNamesRoundTrip) {
  for (CanProtocol p : {CanProtocol::kOdriveCanSimple}) {
    CanProtocol back{};
    ASSERT_TRUE(FromString(ToString(p), &back));
    EXPECT_EQ(back, p);
  }
  CanProtocol unused{};
  EXPECT_FALSE(FromString("cia402", &unused));
  EXPECT_EQ(ErrorOf(Replace(kGood, "right_node_id: 2}", "right_node_id: 2, protocol: cia402}")),
            "team.yaml: robots[0].can.protocol: expected one of odrive_cansimple, got cia402");
}

TEST(TeamConfig, InconsistentAgentTimingIsNamed) {
  auto with = [](const std::string& agent) {
    return ErrorOf(Replace(kGood, "wheel_radius_m: 0.035", "agent: {" + agent + "}"));
  };
  EXPECT_EQ(with("idle_timeout_s: 0.4"),
            "team.yaml: robots[2].agent.idle_timeout_s: expected more than cmd_timeout_s + "
            "agent.stop_ramp_s (0.5 s), got 0.4 s");
  EXPECT_EQ(with("control_rate_hz: 5"),
            "team.yaml: robots[2].agent.control_rate_hz: expected 10..1000 Hz, got 5");
  EXPECT_EQ(with("heartbeat_timeout_s: 0.01"),
            "team.yaml: robots[2].agent.heartbeat_timeout_s: expected two control periods "
            "(0.04 s) to 2 s, got 0.01 s");
  EXPECT_EQ(with("stop_ramp_s: -1"),
            "team.yaml: robots[2].agent.stop_ramp_s: expected 0..60 s, got -1");
  EXPECT_EQ(ErrorOf(Replace(kGood, "wheel_radius_m: 0.035",
                            "cmd_timeout_s: 0.15, agent: {control_rate_hz: 10}")),
            "team.yaml: robots[2].cmd_timeout_s: expected at least two agent control periods "
            "(0.2 s), got 0.15 s");
}

TEST(TeamConfig, MocapSectionHasDefaultsAndIsParsed) {
  const TeamConfig defaults = ParseTeamConfig(kGood, "team.yaml");
  EXPECT_EQ(defaults.mocap.source, "natnet:multicast");
  EXPECT_EQ(defaults.mocap.up_axis, "y");
  EXPECT_EQ(defaults.mocap.multicast_group, "239.255.42.99");
  EXPECT_EQ(defaults.mocap.command_port, 1510u);
  EXPECT_EQ(defaults.mocap.data_port, 1511u);
  const TeamConfig c =
      ParseTeamConfig(std::string(kGood) +
                          "mocap: {source: 'natnet:unicast:10.0.0.2', up_axis: z, data_port: 9000, "
                          "natnet_version: '4.1', stream_timeout_s: 0.2}\n",
                      "team.yaml");
  EXPECT_EQ(c.mocap.source, "natnet:unicast:10.0.0.2");
  EXPECT_EQ(c.mocap.up_axis, "z");
  EXPECT_EQ(c.mocap.data_port, 9000u);
  EXPECT_EQ(c.mocap.natnet_version, "4.1");
  EXPECT_DOUBLE_EQ(c.mocap.stream_timeout_s, 0.2);
}

TEST(TeamConfig, BadMocapValuesAreNamed) {
  auto error = [](const std::string& mocap) {
    return ErrorOf(std::string(kGood) + "mocap: {" + mocap + "}\n");
  };
  EXPECT_EQ(error("up_axis: x"), "team.yaml: mocap.up_axis: expected y or z, got x");
  EXPECT_EQ(error("source: 'udp:1511'"),
            "team.yaml: mocap.source: expected natnet:multicast, natnet:unicast[:HOST], "
            "pcap:FILE or csv:FILE, got udp:1511");
  EXPECT_EQ(error("multicast_group: 10.0.0.1"),
            "team.yaml: mocap.multicast_group: expected a multicast group in "
            "224.0.0.0..239.255.255.255, got 10.0.0.1");
  EXPECT_EQ(error("server_address: motive.local"),
            "team.yaml: mocap.server_address: expected an IPv4 address (a.b.c.d), got "
            "motive.local");
  EXPECT_EQ(error("data_port: 70000"),
            "team.yaml: mocap.data_port: expected 1..65535, got 70000");
  EXPECT_EQ(error("data_port: 1510"),
            "team.yaml: mocap.data_port: expected command_port and data_port to differ, both "
            "are 1510");
  EXPECT_EQ(error("natnet_version: '2.9'"),
            "team.yaml: mocap.natnet_version: expected auto or a NatNet version 3.x / 4.x such "
            "as 4.1, got 2.9");
  EXPECT_EQ(error("stream_timeout_s: 0"),
            "team.yaml: mocap.stream_timeout_s: expected 0.001..3600 s, got 0");
}

TEST(TeamConfig, OnlineLoopKeysHaveDefaultsAndParse) {
  const TeamConfig defaults = ParseTeamConfig(kGood, "team.yaml");
  EXPECT_EQ(defaults.planner.on_robot_loss, RobotLossPolicy::kStop);
  EXPECT_DOUBLE_EQ(defaults.planner.command_expiry_s, 0.1);
  const TeamConfig c = ParseTeamConfig(
      Replace(kGood, "planner: {goal: [5, 3, 0]}",
              "planner: {goal: [5, 3, 0], on_robot_loss: replan, start_timeout_s: 4, "
              "heading_tolerance_rad: 0.1, heading_gain: 3, along_track_gain: 0, "
              "command_expiry_s: 0.2, goal_hold_s: 1}"),
      "team.yaml");
  EXPECT_EQ(c.planner.on_robot_loss, RobotLossPolicy::kReplan);
  EXPECT_EQ(ParseTeamConfig(Replace(kGood, "planner: {goal: [5, 3, 0]}",
                                    "planner: {goal: [5, 3, 0], on_robot_loss: wait}"),
                            "team.yaml")
                .planner.on_robot_loss,
            RobotLossPolicy::kWait);
  EXPECT_DOUBLE_EQ(c.planner.start_timeout_s, 4.0);
  EXPECT_DOUBLE_EQ(c.planner.heading_tolerance_rad, 0.1);
  EXPECT_DOUBLE_EQ(c.planner.heading_gain, 3.0);
  EXPECT_DOUBLE_EQ(c.planner.along_track_gain, 0.0);
  EXPECT_DOUBLE_EQ(c.planner.command_expiry_s, 0.2);
  EXPECT_DOUBLE_EQ(c.planner.goal_hold_s, 1.0);
}

TEST(TeamConfig, RobotLossPolicyNamesRoundTrip) {
  for (RobotLossPolicy p : {RobotLossPolicy::kStop, RobotLossPolicy::kReplan}) {
    RobotLossPolicy back = RobotLossPolicy::kStop;
    ASSERT_TRUE(FromString(ToString(p), &back));
    EXPECT_EQ(back, p);
  }
  RobotLossPolicy unused;
  EXPECT_FALSE(FromString("retry", &unused));
}

TEST(TeamConfig, BadOnlineLoopValuesAreNamed) {
  auto error = [](const std::string& keys) {
    return ErrorOf(
        Replace(kGood, "planner: {goal: [5, 3, 0]}", "planner: {goal: [5, 3, 0], " + keys + "}"));
  };
  EXPECT_EQ(error("on_robot_loss: retry"),
            "team.yaml: planner.on_robot_loss: expected one of stop, replan, wait, got retry");
  EXPECT_EQ(error("command_expiry_s: 0.01"),
            "team.yaml: planner.command_expiry_s: expected at least one control period "
            "(0.02 s), got 0.01");
  EXPECT_EQ(error("heading_tolerance_rad: 2"),
            "team.yaml: planner.heading_tolerance_rad: expected 1e-06..1.5 rad, got 2");
  EXPECT_EQ(error("start_timeout_s: 0"),
            "team.yaml: planner.start_timeout_s: expected 0.001..3600 s, got 0");
}

TEST(TeamConfig, Ros2InterfaceAndPoseSourceParse) {
  const TeamConfig defaults = ParseTeamConfig(kGood, "team.yaml");
  EXPECT_EQ(defaults.robots[0].interface, RobotInterface::kHaul);
  EXPECT_EQ(defaults.mocap.input, PoseSource::kBridge);
  const TeamConfig c = ParseTeamConfig(
      Replace(Replace(kGood, "{id: 2,", "{id: 2, interface: ros2, ros_namespace: /tb3_2,"),
              "{id: 3,", "{id: 3, interface: ros2, ros_namespace: lab/tb3_3,") +
          "mocap: {input: ros2, ros_namespace: mocap}\n",
      "team.yaml");
  EXPECT_EQ(c.robots[1].interface, RobotInterface::kRos2);
  EXPECT_EQ(c.robots[1].ros_namespace, "tb3_2");  // the leading '/' is dropped
  EXPECT_EQ(c.robots[2].ros_namespace, "lab/tb3_3");
  EXPECT_EQ(c.mocap.input, PoseSource::kRos2);
  EXPECT_EQ(c.mocap.ros_namespace, "mocap");
}

TEST(TeamConfig, Ros2EnumNamesRoundTrip) {
  for (RobotInterface i : {RobotInterface::kHaul, RobotInterface::kRos2}) {
    RobotInterface back = RobotInterface::kHaul;
    ASSERT_TRUE(FromString(ToString(i), &back));
    EXPECT_EQ(back, i);
  }
  for (PoseSource p : {PoseSource::kBridge, PoseSource::kRos2}) {
    PoseSource back = PoseSource::kBridge;
    ASSERT_TRUE(FromString(ToString(p), &back));
    EXPECT_EQ(back, p);
  }
  RobotInterface unused_interface;
  EXPECT_FALSE(FromString("ros1", &unused_interface));
  PoseSource unused_source;
  EXPECT_FALSE(FromString("vicon", &unused_source));
}

TEST(TeamConfig, BadRos2SettingsAreNamed) {
  auto robot2 = [](const std::string& keys) {
    return ErrorOf(Replace(kGood, "{id: 2,", "{id: 2, " + keys + ","));
  };
  EXPECT_EQ(robot2("interface: ros1"),
            "team.yaml: robots[1].interface: expected one of haul, ros2, got ros1");
  EXPECT_EQ(robot2("interface: ros2"),
            "team.yaml: robots[1].ros_namespace: required for interface ros2 (the planner "
            "publishes rt/<ros_namespace>/cmd_vel and reads rt/<ros_namespace>/odom), got none");
  EXPECT_EQ(robot2("interface: ros2, ros_namespace: tb3-2"),
            "team.yaml: robots[1].ros_namespace: expected a ROS 2 namespace (tokens of letters, "
            "digits and _ separated by /, none starting with a digit, e.g. tb3_1), got tb3-2");
  EXPECT_EQ(robot2("ros_namespace: 2nd"),
            "team.yaml: robots[1].ros_namespace: expected a ROS 2 namespace (tokens of letters, "
            "digits and _ separated by /, none starting with a digit, e.g. tb3_1), got 2nd");
  EXPECT_EQ(
      ErrorOf(Replace(Replace(kGood, "{id: 2,", "{id: 2, interface: ros2, ros_namespace: tb,"),
                      "{id: 3,", "{id: 3, interface: ros2, ros_namespace: /tb,")),
      "team.yaml: robots[2].ros_namespace: ROS 2 namespace 'tb' is already used by "
      "robots[1].ros_namespace");
  EXPECT_EQ(ErrorOf(std::string(kGood) + "mocap: {input: vicon}\n"),
            "team.yaml: mocap.input: expected one of bridge, ros2, got vicon");
  EXPECT_EQ(ErrorOf(Replace(kGood, "mocap_body: r3", "mocap_body: robot-3") +
                    "mocap: {input: ros2, ros_namespace: vrpn}\n"),
            "team.yaml: robots[2].mocap_body: expected a ROS 2 name (letters, digits and _, not "
            "starting with a digit) for mocap.input ros2, since the pose topic is "
            "rt/vrpn/<body>/pose; got 'robot-3'");
}

TEST(TeamConfig, Ros2RobotsNeedNoCanNodesOfTheirOwn) {
  // Two ROS 2 robots on the default can section (nodes 0 and 1 on can0) are not a clash: their
  // own base drivers own their motors.
  const TeamConfig c = ParseTeamConfig(
      Replace(Replace(kGood, "can: {left_node_id: 3, right_node_id: 4}",
                      "interface: ros2, ros_namespace: a"),
              "can: {left_node_id: 5, right_node_id: 6}", "interface: ros2, ros_namespace: b"),
      "team.yaml");
  EXPECT_EQ(c.robots[2].can.left_node_id, c.robots[1].can.left_node_id);
}

TEST(TeamConfig, Ros2RobotsAndPosesAreRefusedWithSecurityOn) {
  // Only the shared files' presence is checked at load; dummies will do.
  const std::string dir = ::testing::TempDir() + "/ros2_security";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  for (const std::string& f : dds::SharedSecurityFiles(dir)) std::ofstream(f) << "x";
  const std::string secured =
      Replace(kGood, "payload:", "dds: {security: {enabled: true, dir: " + dir + "}}\npayload:");
  EXPECT_EQ(ErrorOf(Replace(secured, "{id: 2,", "{id: 2, interface: ros2, ros_namespace: tb,")),
            "team.yaml: robots[1].interface: ros2 cannot be used with dds.security.enabled: a "
            "ROS 2 robot's own nodes hold no identity in haul's security folder "
            "(deploy/security/README.md), so they cannot join the secured domain");
  EXPECT_EQ(ErrorOf(secured + "mocap: {input: ros2}\n"),
            "team.yaml: mocap.input: ros2 cannot be used with dds.security.enabled: a ROS 2 mocap "
            "driver holds no identity in haul's security folder (deploy/security/README.md); use "
            "haul-mocap-bridge");
  EXPECT_EQ(ErrorOf(secured), "(no error)");
}

// Issue 19, D1: every number has a physical bound, named with its unit, the value short.
TEST(TeamConfigBounds, HugeTinyAndNonFiniteNumbersAreRefusedWithUnitAndShortValue) {
  const std::string robot = "{id: 3, mocap_body: r3, formation: {x_m: -1, y_m: 0}, ";
  auto robot_error = [&](const std::string& key_value) {
    return ErrorOf(Replace(kGood, robot, robot + key_value + ", "));
  };
  EXPECT_EQ(robot_error("gear_ratio: 1e39"),
            "team.yaml: robots[2].gear_ratio: expected 0.01..1000 (motor turns per wheel turn), "
            "got 1e+39");
  EXPECT_EQ(robot_error("max_wheel_speed_radps: 1e308"),
            "team.yaml: robots[2].max_wheel_speed_radps: expected 0.01..1000 rad/s, got 1e+308");
  EXPECT_EQ(robot_error("max_angular_radps: 1e308"),
            "team.yaml: robots[2].max_angular_radps: expected 0.001..100 rad/s, got 1e+308");
  EXPECT_EQ(ErrorOf(Replace(kGood, "wheel_radius_m: 0.035", "wheel_radius_m: 1e-9")),
            "team.yaml: robots[2].wheel_radius_m: expected 0.001..1 m, got 1e-09");
  EXPECT_EQ(robot_error("wheel_separation_m: .nan"),
            "team.yaml: robots[2].wheel_separation_m: expected 0.01..10 m, got nan");
  EXPECT_EQ(robot_error("max_linear_mps: -.inf"),
            "team.yaml: robots[2].max_linear_mps: expected 0.001..20 m/s, got -inf");
  EXPECT_EQ(robot_error("agent: {max_wheel_accel_radps2: 1e300}"),
            "team.yaml: robots[2].agent.max_wheel_accel_radps2: expected 0.01..100000 rad/s^2, got "
            "1e+300");
  EXPECT_EQ(robot_error("gear_ratio: 500, max_wheel_speed_radps: 100"),
            "team.yaml: robots[2].max_wheel_speed_radps: expected at most 2000 rev/s at the motor "
            "(max_wheel_speed_radps * gear_ratio / 2 pi), got 7957.75 rev/s");
  // A number written with 309 digits is shown short.
  EXPECT_EQ(robot_error("gear_ratio: 1" + std::string(308, '0')),
            "team.yaml: robots[2].gear_ratio: expected 0.01..1000 (motor turns per wheel turn), "
            "got 1e+308");
  EXPECT_EQ(ErrorOf(Replace(kGood, "x_m: 1, y_m: 2", "x_m: 1e308, y_m: 2")),
            "team.yaml: obstacles[0].x_m: expected -1000..1000 m, got 1e+308");
  EXPECT_EQ(ErrorOf(Replace(kGood, "goal: [5, 3, 0]", "goal: [5, 3e300, 0]")),
            "team.yaml: planner.goal[1]: expected -1000..1000 m, got 3e+300");
  EXPECT_EQ(ErrorOf(Replace(kGood, "formation: {x_m: 1, y_m: 1}", "formation: {x_m: 1, y_m: 1e9}")),
            "team.yaml: robots[0].formation.y_m: expected -100..100 m, got 1e+09");
}

// Issue 19, D1: a config made in code meets the same bounds in Validate().
TEST(TeamConfigBounds, ValidateHoldsAConfigMadeInCodeToTheBounds) {
  TeamConfig c = ParseTeamConfig(kGood, "team.yaml");
  c.robots[1].gear_ratio = 1e39;
  try {
    Validate(c);
    FAIL() << "a gear ratio of 1e39 passed";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "team.yaml: robots[1].gear_ratio: expected 0.01..1000 (motor turns per wheel turn), "
              "got 1e+39");
  }
}

// Issue 19, D6: a planner rate with no bound overflowed the planner's clock.
TEST(TeamConfigBounds, PlannerRateIsBounded) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "planner: {", "planner: {control_rate_hz: 1e-20, ")),
            "team.yaml: planner.control_rate_hz: expected 0.1..1000 Hz, got 1e-20");
  EXPECT_EQ(ErrorOf(Replace(kGood, "planner: {", "planner: {step_time_s: 1e30, ")),
            "team.yaml: planner.step_time_s: expected 0.001..3600 s, got 1e+30");
}

// Issue 19, D4: "vcan0" and "socketcan:vcan0" are one bus.
TEST(TeamConfigBounds, DuplicateNodeIdsAreFoundAcrossSpellingsOfOneBus) {
  const std::string text =
      Replace(Replace(kGood, "can: {left_node_id: 1, right_node_id: 2}",
                      "can: {interface: vcan0, left_node_id: 1, right_node_id: 2}"),
              "can: {left_node_id: 3, right_node_id: 4}",
              "can: {interface: 'socketcan:vcan0', left_node_id: 2, right_node_id: 4}");
  EXPECT_EQ(ErrorOf(text),
            "team.yaml: robots[1].can.left_node_id: CAN node id 2 on socketcan:vcan0 is already "
            "used by robots[0].can.right_node_id");
  EXPECT_EQ(ErrorOf(Replace(kGood, "can: {left_node_id: 1,",
                            "can: {interface: 'bogus:x', "
                            "left_node_id: 1,")),
            "team.yaml: robots[0].can.interface: expected a CAN bus IFACE, socketcan:IFACE or "
            "unixbus:NAME, got bogus:x");
  EXPECT_EQ(CanonicalCanBus("vcan0"), "socketcan:vcan0");
  EXPECT_EQ(CanonicalCanBus("unixbus:b"), "unixbus:b");
  EXPECT_EQ(CanonicalCanBus("unixbus:"), "");
}

// Issue 19, messages: the preset is checked at load, with its key.
TEST(TeamConfigBounds, UnknownPresetIsNamedWithItsKey) {
  EXPECT_EQ(ErrorOf(Replace(kGood, "planner: {", "planner: {preset: magic, ")),
            "team.yaml: planner.preset: expected a planner preset (paper-table or "
            "reference-code), got magic");
}

// Issue 16: the planning method is a team-file key, checked at load with its key.
TEST(TeamConfigBounds, PlanningMethodIsReadAndAnUnknownOneIsNamed) {
  EXPECT_EQ(ParseTeamConfig(kGood, "team.yaml").planner.method, "fg");
  EXPECT_EQ(ParseTeamConfig(Replace(kGood, "planner: {", "planner: {method: mpc-p-g, "),
                            "team.yaml")
                .planner.method,
            "mpc-p-g");
  EXPECT_EQ(ErrorOf(Replace(kGood, "planner: {", "planner: {method: rrt, ")),
            "team.yaml: planner.method: expected a planning method (fg or mpc-c-g or mpc-c-gf "
            "or mpc-p-g or mpc-p-gf), got rrt");
}

// Issue 19, messages: what is not a YAML file says so.
TEST(TeamConfigBounds, ADirectoryIsNotCalledEmpty) {
  try {
    LoadTeamConfig(::testing::TempDir());
    FAIL() << "a directory loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              ::testing::TempDir() + ": is a directory, expected a YAML file");
  }
}

}  // namespace
}  // namespace haul
