#pragma once
// The team configuration (deploy/config/team.yaml): one schema, one loader, one Validate(),
// used by every haul process. Field names carry their units; the key table (deploy/config/
// README.md) is printed from the loader's schema.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "haul/common/dds.h"
#include "haul/common/names.h"
#include "haul/common/schema.h"
#include "haul/common/se2.h"

namespace haul {

// Motor-controller protocols the agent speaks; names in team.yaml through one table.
enum class CanProtocol : uint32_t { kOdriveCanSimple = 0 };
inline constexpr NamedValue<CanProtocol> kCanProtocolNames[] = {
    {CanProtocol::kOdriveCanSimple, "odrive_cansimple"}};
const char* ToString(CanProtocol protocol);                       // "odrive_cansimple"
bool FromString(const std::string& text, CanProtocol* protocol);  // false: no such protocol

// How the planner reaches a robot: through its haul-agent (RobotCommand / RobotStatus), or
// through the robot's own ROS 2 base driver (geometry_msgs/Twist on rt/<ros_namespace>/cmd_vel,
// nav_msgs/Odometry from rt/<ros_namespace>/odom). Names in team.yaml through one table.
enum class RobotInterface : uint32_t { kHaul = 0, kRos2 = 1 };
inline constexpr NamedValue<RobotInterface> kRobotInterfaceNames[] = {
    {RobotInterface::kHaul, "haul"}, {RobotInterface::kRos2, "ros2"}};
const char* ToString(RobotInterface interface);                       // "haul", "ros2"
bool FromString(const std::string& text, RobotInterface* interface);  // false: no such interface

// Where the planner's poses come from: haul-mocap-bridge's MocapFrame, or one ROS 2
// geometry_msgs/PoseStamped topic per rigid body, rt/<mocap.ros_namespace>/<body>/pose (as
// vrpn_mocap, mocap4r2 and mocap_optitrack publish them). Names in team.yaml: "bridge", "ros2".
enum class PoseSource : uint32_t { kBridge = 0, kRos2 = 1 };
inline constexpr NamedValue<PoseSource> kPoseSourceNames[] = {{PoseSource::kBridge, "bridge"},
                                                              {PoseSource::kRos2, "ros2"}};
const char* ToString(PoseSource source);
bool FromString(const std::string& text, PoseSource* source);

// A CAN bus named in one spelling, so that two names of one bus compare equal: "can0" and
// "socketcan:can0" are both "socketcan:can0"; "unixbus:NAME" stays as it is. Empty when `spec`
// names no known transport (socketcan, unixbus) or no bus.
std::string CanonicalCanBus(const std::string& spec);

struct CanConfig {
  // CAN bus: "can0" / "socketcan:can0" (SocketCAN, vcan0 in tests) or "unixbus:NAME" (the
  // userspace bus of haul/can/can_bus.h).
  std::string interface = "can0";
  uint32_t left_node_id = 0;  // motor-controller CAN node ids, 0..63 (ODrive CAN Simple)
  uint32_t right_node_id = 1;
  CanProtocol protocol = CanProtocol::kOdriveCanSimple;
};

// The robot agent's loop and watchdog (robot_agent/README.md).
struct AgentSettings {
  double control_rate_hz = 50.0;         // Set_Input_Vel stream and status rate
  double max_wheel_accel_radps2 = 40.0;  // wheel acceleration limit while following commands
  double stop_ramp_s = 0.25;             // stale command: wheels ramp to zero within this
  double idle_timeout_s = 5.0;           // no command for this long: axes to IDLE
  double heartbeat_timeout_s = 0.3;      // controller heartbeat missing this long: fault
  double start_timeout_s = 3.0;          // bounded wait for CLOSED_LOOP_CONTROL at start
  // 0: normal scheduling. 1..99: the control loop and CAN reader threads at SCHED_FIFO of this
  // priority, when the process may (root, or the unit's LimitRTPRIO=); else a warning.
  int realtime_priority = 0;
  bool lock_memory =
      false;  // mlockall when the process may (LimitMEMLOCK=infinity); else a warning
};

struct RobotConfig {
  uint32_t id = 0;                  // unique, >= 1
  std::string mocap_body;           // rigid-body name in the mocap stream
  std::optional<Vec2> formation_m;  // offset from the payload centroid, payload frame; empty = auto
  CanConfig can;
  double wheel_radius_m = 0.033;
  double wheel_separation_m = 0.287;
  double gear_ratio = 1.0;  // motor turns per wheel turn
  int left_direction = 1;   // +1 or -1: sign from wheel-forward to motor-positive
  int right_direction = -1;
  double max_wheel_speed_radps = 8.0;  // at the wheel
  double max_linear_mps = 0.26;
  double max_angular_radps = 1.82;
  double cmd_timeout_s = 0.25;  // agent stops the motors when no fresh command arrives
  // haul: a haul-agent drives the motors (can, agent); ros2: the robot's own ROS 2 base driver
  // does, and the planner talks to it on the ROS 2 topics under ros_namespace.
  RobotInterface interface = RobotInterface::kHaul;
  // ROS 2 namespace of the robot ("tb3_1", or "lab/tb3_1"; a leading '/' is dropped): required
  // for interface ros2. Tokens of letters, digits and '_' separated by '/', none starting with a
  // digit.
  std::string ros_namespace;
  AgentSettings agent;
};

struct Obstacle {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;  // 0: a point obstacle
};

// What haul-planner does when a robot is lost (liveliness, status timeout or a fault bit):
// stop the team and exit, or stop, drop the robot, re-measure the formation and continue.
enum class RobotLossPolicy : uint32_t { kStop = 0, kReplan = 1, kWait = 2 };
inline constexpr NamedValue<RobotLossPolicy> kRobotLossPolicyNames[] = {
    {RobotLossPolicy::kStop, "stop"},
    {RobotLossPolicy::kReplan, "replan"},
    {RobotLossPolicy::kWait, "wait"}};
const char* ToString(RobotLossPolicy policy);                       // "stop", "replan", "wait"
bool FromString(const std::string& text, RobotLossPolicy* policy);  // false: no such policy

// The planner's noise presets as the team file names them (planner.preset); the planner maps
// them to its Preset values (planner/src/problem.cc), and the loader refuses any other name.
inline constexpr const char* kPlannerPresetNames[] = {"paper-table", "reference-code"};
// What plans each tick (planner.method): MR.CAP's factor graph or one of the paper's baselines,
// as planner/include/haul/planner/methods.h names them (planner_methods_test keeps the two
// lists equal).
inline constexpr const char* kPlannerMethodNames[] = {"fg", "mpc-c-g", "mpc-c-gf", "mpc-p-g",
                                                      "mpc-p-gf"};

struct PlannerSettings {
  double control_rate_hz = 50.0;
  int steps = 20;                      // N, waypoints from start to goal
  double step_time_s = 8.0;            // Ts of the centroid motion model
  std::string preset = "paper-table";  // noise preset (see bench/scenarios/README.md)
  std::string method = "fg";           // what plans each tick: one of kPlannerMethodNames
  Pose2 goal;                          // payload-centroid goal in the world frame
  double goal_tolerance_m = 0.01;
  double system_radius_m = 0.5;         // disk covering payload and robots
  double safety_margin_m = 0.25;        // added to the system radius for the safety bubble
  double mocap_timeout_s = 0.1;         // planner stops the team when mocap is older than this
  double formation_tolerance_m = 0.05;  // measured vs configured formation at start
  double robot_status_timeout_s = 0.3;
  // haul-planner's online loop (planner/include/haul/planner/online.h).
  double start_timeout_s = 10.0;  // bounded wait for every mocap body and agent at start
  // stop: stop the team, exit 3; replan: drop the robot, re-measure, go on; wait: stop the team
  // until the robot is healthy again (an agent restarted), at most start_timeout_s, then go on
  // with it, or stop and exit 3.
  RobotLossPolicy on_robot_loss = RobotLossPolicy::kStop;
  double heading_tolerance_rad = 0.05;  // robots pivot until within this of the travel heading
  double heading_gain = 2.0;            // 1/s: yaw rate per rad of heading error while driving
  double along_track_gain = 0.5;        // 1/s: speed per m of lag behind the plan
  double command_expiry_s = 0.1;        // RobotCommand::expires_ns = created + this
  double goal_hold_s = 0.5;             // STOP commands this long at the goal, then exit
};

// DDS Security for every process of the team (deploy/security/README.md): one switch.
struct DdsSecuritySettings {
  bool enabled = false;
  // The security folder (haul-security team makes it), relative to the team file. Each process
  // uses its role's identity in it: planner/, bridge/, monitor/, agent-<id>/.
  std::string dir = "../security";
  // A handshake that has not ended after this long makes the participant start afresh
  // (haul/common/dds.h, SecurityOptions::stuck_handshake_s); 0 turns that off; 1..60 s.
  double restart_stuck_handshake_s = 4.0;
};

struct DdsSettings {
  uint32_t domain_id = 0;
  std::string profiles_file = "../dds/haul_profiles.xml";  // relative to the team file
  // The participant profile in profiles_file: haul_participant (LAN), haul_participant_loopback
  // (one host), haul_participant_discovery_client (through a Discovery Server).
  std::string participant_profile = "haul_participant";
  DdsSecuritySettings security;
};

// How haul-mocap-bridge reaches the motion-capture system (OptiTrack NatNet).
struct MocapSettings {
  // Default for the bridge's --source: natnet:multicast, natnet:unicast[:HOST], pcap:FILE or
  // csv:FILE (see mocap_bridge/README.md).
  std::string source = "natnet:multicast";
  std::string up_axis = "y";  // the axis Motive streams as up: "y" (Motive's default) or "z"
  std::string server_address = "127.0.0.1";  // Motive's IPv4 address (commands, unicast)
  std::string local_address = "0.0.0.0";     // IPv4 interface to listen / join the group on
  std::string multicast_group = "239.255.42.99";
  uint32_t command_port = 1510;
  uint32_t data_port = 1511;
  // "auto": learnt from SERVERINFO; else "3.1", "4.1", ...: for captures without SERVERINFO.
  std::string natnet_version = "auto";
  double stream_timeout_s = 0.5;      // no frame for this long: warn, and (unicast) reconnect
  double keepalive_interval_s = 1.0;  // unicast: keep-alive to the server this often
  // haul-planner: bridge (MocapFrame from haul-mocap-bridge) or ros2 (PoseStamped per body).
  PoseSource input = PoseSource::kBridge;
  // For input ros2: the namespace of the mocap driver's topics, rt/<ros_namespace>/<body>/pose;
  // empty: rt/<body>/pose. Same syntax as RobotConfig::ros_namespace.
  std::string ros_namespace;
};

struct TeamConfig {
  std::string source;  // file it was loaded from (for messages)
  std::string team_name = "team";
  std::string payload_mocap_body = "payload";
  DdsSettings dds;
  MocapSettings mocap;
  std::vector<RobotConfig> robots;
  PlannerSettings planner;
  std::vector<Obstacle> obstacles;

  const RobotConfig* FindRobot(uint32_t id) const;
};

// Loads and validates a team file. Throws ConfigError naming the file, the key path and the
// value: "team.yaml: robots[2].wheel_radius_m: expected a positive number, got -0.03".
// dds.profiles_file and dds.security.dir are resolved relative to the team file's folder; with
// dds.security.enabled, the files every role shares must be in dds.security.dir.
TeamConfig LoadTeamConfig(const std::string& file_path);
TeamConfig ParseTeamConfig(const std::string& yaml_text, const std::string& source_name);

// Cross-field checks (unique ids, bodies and CAN node ids, sane limits). Throws ConfigError
// naming `config.source` and the offending key.
void Validate(const TeamConfig& config);

// The schemas other files reuse: an obstacle {x_m, y_m, radius_m} and an offset {x_m, y_m}.
Schema<Obstacle> ObstacleSchema();
Schema<Vec2> OffsetSchema();

// The team file's schema as documentation rows (every key, its type, range, default, meaning).
std::vector<FieldDoc> TeamConfigFields();

// How a process of this team joins DDS: the team's domain, profiles file and participant
// profile and, when dds.security.enabled, the identity of `role` (dds::kPlannerRole,
// dds::kBridgeRole, dds::kMonitorRole, dds::AgentRole(id); haul/common/dds_security.h).
// `name` is the participant name that discovery tools show.
dds::ParticipantOptions ParticipantOptionsFor(const TeamConfig& team, const std::string& role,
                                              const std::string& name);

}  // namespace haul
