#include "haul/common/team_config.h"

#include <arpa/inet.h>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "haul/common/bounds.h"
#include "haul/common/dds_security.h"
#include "haul/common/schema.h"
#include "haul/common/yaml_config.h"

namespace haul {
namespace {

[[noreturn]] void Fail(const TeamConfig& c, const std::string& key, const std::string& what) {
  throw ConfigError(c.source + ": " + key + ": " + what);
}

constexpr Bound kPlannerSteps{1, 100000, "steps"};

template <class T>
using Member = std::string T::*;

// A text member whose value `check` accepts ("" when good, else what was expected).
template <class T>
typename Schema<T>::Reader CheckedText(Member<T> m, std::string (*check)(const std::string&)) {
  return [m, check](const YamlNode& n, T* t) {
    const std::string what = check(n.AsString());
    if (!what.empty()) n.Fail("expected " + what + ", got " + n.Describe());
    t->*m = n.AsString();
  };
}

std::string CheckCanBus(const std::string& v) {
  return CanonicalCanBus(v).empty() ? "a CAN bus IFACE, socketcan:IFACE or unixbus:NAME" : "";
}

// +1 or -1, into an int member.
template <class T>
typename Schema<T>::Reader Direction(int T::*m) {
  return [m](const YamlNode& n, T* t) {
    const int64_t d = n.AsInteger();
    if (d != 1 && d != -1) n.Fail("expected 1 or -1, got " + n.Describe());
    t->*m = static_cast<int>(d);
  };
}

Schema<CanConfig> CanSchema() {
  Schema<CanConfig> s;
  s.Custom("interface", CheckedText<CanConfig>(&CanConfig::interface, CheckCanBus), "text",
           "IFACE, socketcan:IFACE, unixbus:NAME", "can0",
           "CAN bus: SocketCAN (can0 on hardware, vcan0 in tests) or the userspace unixbus")
      .Integer("left_node_id", &CanConfig::left_node_id, bounds::kCanNodeId,
               "left motor controller's CAN node id, unique per bus")
      .Integer("right_node_id", &CanConfig::right_node_id, bounds::kCanNodeId,
               "right motor controller's CAN node id, unique per bus")
      .Enum("protocol", &CanConfig::protocol, kCanProtocolNames, "motor-controller protocol");
  return s;
}

Schema<AgentSettings> AgentSchema() {
  using A = AgentSettings;
  Schema<A> s;
  s.Number("control_rate_hz", &A::control_rate_hz, bounds::kAgentRateHz,
           "Set_Input_Vel stream and RobotStatus rate")
      .Number("max_wheel_accel_radps2", &A::max_wheel_accel_radps2, bounds::kWheelAccelRadps2,
              "wheel acceleration limit while following commands")
      .Number("stop_ramp_s", &A::stop_ramp_s, bounds::kShortTimeS,
              "stale command: both wheels ramp to zero within this (at most 2 s)")
      .Number("idle_timeout_s", &A::idle_timeout_s, bounds::kTimeoutS,
              "no command this long: axes IDLE (more than cmd_timeout_s + stop_ramp_s)")
      .Number("heartbeat_timeout_s", &A::heartbeat_timeout_s, bounds::kTimeoutS,
              "a controller silent this long is a fault (two periods to 2 s)")
      .Number("start_timeout_s", &A::start_timeout_s, bounds::kTimeoutS,
              "bounded wait for CLOSED_LOOP_CONTROL at start (at most 60 s)")
      .Integer("realtime_priority", &A::realtime_priority, bounds::kRealtimePriority,
               "SCHED_FIFO priority of the loop and CAN reader when the process may")
      .Bool("lock_memory", &A::lock_memory, "mlockall when the process may");
  return s;
}

// A ROS 2 name of one or more tokens ("tb3_1", "lab/tb3_1"), as rcl accepts inside a topic
// name: letters, digits and '_', tokens separated by single '/', no token starting with a digit.
bool IsRosName(const std::string& text) {
  static const std::regex kName("[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*");
  return std::regex_match(text, kName);
}

// A namespace from the file, with one leading '/' dropped (ROS writes "/tb3_1").
template <class T>
typename Schema<T>::Reader RosNamespace(Member<T> m) {
  return [m](const YamlNode& n, T* t) {
    std::string text = n.AsString();
    if (text.size() > 1 && text[0] == '/') text.erase(0, 1);
    if (!IsRosName(text)) {
      n.Fail(
          "expected a ROS 2 namespace (tokens of letters, digits and _ separated by /, none "
          "starting with a digit, e.g. tb3_1), got " +
          n.Describe());
    }
    t->*m = text;
  };
}

void ReadFormation(const YamlNode& n, RobotConfig* r) {
  if (n.IsScalar() && n.AsString() == "auto") return r->formation_m.reset();
  if (!n.IsMap()) n.Fail("expected 'auto' or {x_m: .., y_m: ..}, got " + n.Describe());
  r->formation_m = OffsetSchema().Read(n);
}

void RobotDrive(Schema<RobotConfig>* s) {
  using R = RobotConfig;
  s->Number("wheel_radius_m", &R::wheel_radius_m, bounds::kWheelRadiusM, "wheel radius")
      .Number("wheel_separation_m", &R::wheel_separation_m, bounds::kWheelSeparationM,
              "distance between the wheel contact points")
      .Number("gear_ratio", &R::gear_ratio, bounds::kGearRatio, "motor turns per wheel turn")
      .Custom("left_direction", Direction<R>(&R::left_direction), "integer", "1, -1", "1",
              "motor sign for wheel-forward (mirrored motors: -1)")
      .Custom("right_direction", Direction<R>(&R::right_direction), "integer", "1, -1", "-1",
              "motor sign for wheel-forward")
      .Number("max_wheel_speed_radps", &R::max_wheel_speed_radps, bounds::kWheelSpeedRadps,
              "wheel speed limit; commands are saturated keeping v/w")
      .Number("max_linear_mps", &R::max_linear_mps, bounds::kLinearSpeedMps,
              "linear speed limit (at most max_wheel_speed_radps * wheel_radius_m)")
      .Number("max_angular_radps", &R::max_angular_radps, bounds::kAngularSpeedRadps,
              "angular speed limit")
      .Number("cmd_timeout_s", &R::cmd_timeout_s, bounds::kTimeoutS,
              "the agent stops the motors this long after the last fresh command (at most 2 s)");
}

Schema<RobotConfig> RobotSchema() {
  using R = RobotConfig;
  Schema<R> s;
  s.Integer("id", &R::id, bounds::kRobotId, "unique robot id", Need::kRequired)
      .Text("mocap_body", &R::mocap_body, "rigid-body name of this robot in the mocap stream",
            Need::kRequired)
      .Custom("formation", ReadFormation, "section", "auto or {x_m, y_m}", "",
              "offset from the payload centroid in the payload frame (m), or auto: measured at "
              "start", Need::kRequired)
      .Section("can", &R::can, CanSchema(), "the robot's CAN bus and motor controllers");
  RobotDrive(&s);
  s.Enum("interface", &R::interface, kRobotInterfaceNames,
         "haul: driven by haul-agent; ros2: by the robot's own ROS 2 base driver")
      .Custom("ros_namespace", RosNamespace<R>(&R::ros_namespace), "text", "ROS 2 name", "",
              "the robot's ROS 2 namespace; required for interface ros2")
      .Section("agent", &R::agent, AgentSchema(), "haul-agent's loop and watchdog");
  return s;
}

template <class T>
typename Schema<T>::Reader PresetName(Member<T> m) {
  return [m](const YamlNode& n, T* t) {
    const std::string name = n.AsString();
    std::string known;
    for (const char* p : kPlannerPresetNames) {
      if (name == p) {
        t->*m = name;
        return;
      }
      known += (known.empty() ? "" : " or ") + std::string(p);
    }
    n.Fail("expected a planner preset (" + known + "), got " + n.Describe());
  };
}

void ReadGoal(const YamlNode& n, PlannerSettings* p) {
  const std::vector<double> g =
      n.AsBoundedNumbers({bounds::kPositionM, bounds::kPositionM, bounds::kAngleRad});
  p->goal = {g[0], g[1], WrapAngle(g[2])};
}

// haul-planner's online-loop keys.
void OnlineLoopFields(Schema<PlannerSettings>* s) {
  using P = PlannerSettings;
  s->Number("start_timeout_s", &P::start_timeout_s, bounds::kTimeoutS,
            "bounded wait for every mocap body and agent at start (at most 600 s)")
      .Enum("on_robot_loss", &P::on_robot_loss, kRobotLossPolicyNames,
            "a lost robot: stop the team and exit 3, replan without it, or wait for it")
      .Number("heading_tolerance_rad", &P::heading_tolerance_rad, bounds::kHeadingToleranceRad,
              "robots pivot until within this of the travel heading (less than pi/2)")
      .Number("heading_gain", &P::heading_gain, bounds::kGainPerS,
              "yaw rate per rad of heading error while driving")
      .Number("along_track_gain", &P::along_track_gain, bounds::kGainPerS,
              "speed per m of lag behind the plan")
      .Number("command_expiry_s", &P::command_expiry_s, bounds::kTimeoutS,
              "RobotCommand::expires_ns = created + this (at least one control period)")
      .Number("goal_hold_s", &P::goal_hold_s, bounds::kShortTimeS,
              "STOP commands this long at the goal, then exit");
}

Schema<PlannerSettings> PlannerSchema() {
  using P = PlannerSettings;
  Schema<P> s;
  s.Number("control_rate_hz", &P::control_rate_hz, bounds::kPlannerRateHz, "planner tick rate")
      .Integer("steps", &P::steps, kPlannerSteps, "N, waypoints from start to goal")
      .Number("step_time_s", &P::step_time_s, bounds::kStepTimeS,
              "Ts of the centroid motion model")
      .Custom("preset", PresetName<P>(&P::preset), "one of", "paper-table, reference-code",
              "paper-table", "noise preset (bench/scenarios/README.md)")
      .Custom("goal", ReadGoal, "pose", "[x_m, y_m, yaw_rad]", "",
              "payload-centroid goal in the world frame", Need::kRequired)
      .Number("goal_tolerance_m", &P::goal_tolerance_m, bounds::kToleranceM,
              "the goal is reached within this")
      .Number("system_radius_m", &P::system_radius_m, bounds::kSystemRadiusM,
              "disk covering payload and robots")
      .Number("safety_margin_m", &P::safety_margin_m, bounds::kMarginM,
              "added to the system radius for the safety bubble")
      .Number("mocap_timeout_s", &P::mocap_timeout_s, bounds::kTimeoutS,
              "the planner stops the team when mocap is older than this")
      .Number("formation_tolerance_m", &P::formation_tolerance_m, bounds::kToleranceM,
              "measured vs configured formation at start")
      .Number("robot_status_timeout_s", &P::robot_status_timeout_s, bounds::kTimeoutS,
              "a robot whose status is older than this is lost");
  OnlineLoopFields(&s);
  return s;
}

void ReadStuckHandshake(const YamlNode& n, DdsSecuritySettings* s) {
  s->restart_stuck_handshake_s = n.AsBounded(bounds::kStuckHandshakeS);
  if (s->restart_stuck_handshake_s != 0.0 && s->restart_stuck_handshake_s < 1.0) {
    n.Fail("expected 0 (off) or 1..60 s, got " + n.Describe());
  }
}

Schema<DdsSecuritySettings> SecuritySchema() {
  using S = DdsSecuritySettings;
  Schema<S> s;
  s.Bool("enabled", &S::enabled, "authenticated, encrypted, access-controlled DDS")
      .Text("dir", &S::dir, "the security folder (haul-security team), relative to the team file")
      .Custom("restart_stuck_handshake_s", ReadStuckHandshake, "number", "0 (off) or 1..60 s",
              "4", "a handshake unfinished this long makes the participant start afresh");
  return s;
}

Schema<DdsSettings> DdsSchema() {
  using D = DdsSettings;
  Schema<D> s;
  s.Integer("domain_id", &D::domain_id, bounds::kDomainId, "every process of one team uses the same")
      .Text("profiles_file", &D::profiles_file, "QoS profiles, relative to the team file")
      .Text("participant_profile", &D::participant_profile,
            "haul_participant (LAN), haul_participant_loopback (one host) or "
            "haul_participant_discovery_client")
      .Section("security", &D::security, SecuritySchema(), "DDS Security for every process");
  return s;
}

std::string CheckIpv4(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1 ? "" : "an IPv4 address (a.b.c.d)";
}

std::string CheckMulticastGroup(const std::string& text) {
  if (!CheckIpv4(text).empty()) return CheckIpv4(text);
  const int first = std::stoi(text);
  return first >= 224 && first <= 239 ? "" : "a multicast group in 224.0.0.0..239.255.255.255";
}

std::string CheckMocapSource(const std::string& text) {
  const std::regex kSource("natnet:multicast|natnet:unicast(:.+)?|pcap:.+|csv:.+");
  return std::regex_match(text, kSource)
             ? ""
             : "natnet:multicast, natnet:unicast[:HOST], pcap:FILE or csv:FILE";
}

std::string CheckNatNetVersion(const std::string& text) {
  const std::regex kVersion("auto|[34]\\.[0-9]{1,3}(\\.[0-9]{1,3}){0,2}");
  return std::regex_match(text, kVersion)
             ? ""
             : "auto or a NatNet version 3.x / 4.x such as 4.1";
}

std::string CheckUpAxis(const std::string& text) {
  return text == "y" || text == "z" ? "" : "y or z";
}

void MocapNetworkFields(Schema<MocapSettings>* s) {
  using M = MocapSettings;
  s->Custom("server_address", CheckedText<M>(&M::server_address, CheckIpv4), "text", "IPv4",
            "127.0.0.1", "Motive's IPv4 address: commands, and unicast when no HOST")
      .Custom("local_address", CheckedText<M>(&M::local_address, CheckIpv4), "text", "IPv4",
              "0.0.0.0", "IPv4 interface to listen on and join the group on")
      .Custom("multicast_group", CheckedText<M>(&M::multicast_group, CheckMulticastGroup),
              "text", "224.0.0.0..239.255.255.255", "239.255.42.99",
              "Motive > Streaming > Multicast Interface")
      .Integer("command_port", &M::command_port, bounds::kUdpPort, "Motive's command port")
      .Integer("data_port", &M::data_port, bounds::kUdpPort,
               "Motive's data port (multicast, and the unicast listening port)");
}

Schema<MocapSettings> MocapSchema() {
  using M = MocapSettings;
  Schema<M> s;
  s.Custom("source", CheckedText<M>(&M::source, CheckMocapSource), "text",
           "natnet:multicast, natnet:unicast[:HOST], pcap:FILE, csv:FILE", "natnet:multicast",
           "haul-mocap-bridge's default --source")
      .Custom("up_axis", CheckedText<M>(&M::up_axis, CheckUpAxis), "one of", "y, z", "y",
              "the axis Motive streams as up");
  MocapNetworkFields(&s);
  s.Custom("natnet_version", CheckedText<M>(&M::natnet_version, CheckNatNetVersion), "text",
           "auto, 3.x, 4.x", "auto", "auto: learnt from SERVERINFO; a version for captures")
      .Number("stream_timeout_s", &M::stream_timeout_s, bounds::kTimeoutS,
              "no frame for this long: warn, and (unicast) connect again")
      .Number("keepalive_interval_s", &M::keepalive_interval_s, bounds::kPeriodS,
              "unicast: keep-alive to Motive this often")
      .Enum("input", &M::input, kPoseSourceNames,
            "haul-planner's poses: bridge (MocapFrame) or ros2 (PoseStamped per body)")
      .Custom("ros_namespace", RosNamespace<M>(&M::ros_namespace), "text", "ROS 2 name", "",
              "input ros2: the mocap driver's namespace; empty: rt/<body>/pose");
  return s;
}

void ReadPayload(const YamlNode& n, TeamConfig* c) {
  n.ExpectKeys({"mocap_body"});
  c->payload_mocap_body = n.String("mocap_body");
}

// With security on, the files every role shares must be there: named now, not at the first
// participant.
void CheckSecurityFolder(const TeamConfig& c) {
  if (!c.dds.security.enabled) return;
  for (const std::string& file : dds::SharedSecurityFiles(c.dds.security.dir)) {
    if (!std::ifstream(file)) {
      Fail(c, "dds.security.dir",
           "DDS Security is enabled but " + file +
               " cannot be read (make the folder with haul-security team; "
               "deploy/security/README.md)");
    }
  }
}

void CheckPorts(const YamlNode& root, const MocapSettings& m) {
  if (m.command_port != m.data_port) return;
  const YamlNode mocap = root.Child("mocap");
  mocap.Child(mocap.Has("data_port") ? "data_port" : "command_port")
      .Fail("expected command_port and data_port to differ, both are " +
            std::to_string(m.data_port));
}

// The bounds again, for a config made in code rather than loaded: what the agent turns into
// wheel speeds must be within them whatever its origin.
void ValidateRobotBounds(const TeamConfig& c, const std::string& at, const RobotConfig& r) {
  const std::string error = RobotSchema().CheckBounds(r);
  if (!error.empty()) throw ConfigError(c.source + ": " + at + "." + error);
  const double motor_rev_s = r.max_wheel_speed_radps * r.gear_ratio / (2.0 * kPi);
  if (motor_rev_s > bounds::kMotorSpeedRevS.max) {
    Fail(c, at + ".max_wheel_speed_radps",
         "expected at most " + ShortNumber(bounds::kMotorSpeedRevS.max) +
             " rev/s at the motor (max_wheel_speed_radps * gear_ratio / 2 pi), got " +
             ShortNumber(motor_rev_s) + " rev/s");
  }
}

// The agent's timing must hang together: checks between its own keys.
void ValidateAgent(const TeamConfig& c, const std::string& at, const RobotConfig& r) {
  const AgentSettings& a = r.agent;
  auto seconds = [](double v) { return ShortNumber(v) + " s"; };
  const double period_s = 1.0 / a.control_rate_hz;
  if (r.cmd_timeout_s < 2.0 * period_s) {
    Fail(c, at + ".cmd_timeout_s",
         "expected at least two agent control periods (" + seconds(2.0 * period_s) + "), got " +
             seconds(r.cmd_timeout_s));
  }
  if (a.stop_ramp_s > 2.0) {
    Fail(c, at + ".agent.stop_ramp_s", "expected at most 2 s, got " + seconds(a.stop_ramp_s));
  }
  if (a.idle_timeout_s <= r.cmd_timeout_s + a.stop_ramp_s) {
    Fail(c, at + ".agent.idle_timeout_s",
         "expected more than cmd_timeout_s + agent.stop_ramp_s (" +
             seconds(r.cmd_timeout_s + a.stop_ramp_s) + "), got " + seconds(a.idle_timeout_s));
  }
  if (a.heartbeat_timeout_s < 2.0 * period_s || a.heartbeat_timeout_s > 2.0) {
    Fail(c, at + ".agent.heartbeat_timeout_s",
         "expected two control periods (" + seconds(2.0 * period_s) + ") to 2 s, got " +
             seconds(a.heartbeat_timeout_s));
  }
  if (a.start_timeout_s > 60.0) {
    Fail(c, at + ".agent.start_timeout_s",
         "expected at most 60 s, got " + seconds(a.start_timeout_s));
  }
}

// A command must outlive one planner period, or every command dies before the next one.
void ValidateOnlineLoop(const TeamConfig& c) {
  const PlannerSettings& p = c.planner;
  const double period_s = 1.0 / p.control_rate_hz;
  if (p.command_expiry_s < period_s) {
    Fail(c, "planner.command_expiry_s",
         "expected at least one control period (" + ShortNumber(period_s) + " s), got " +
             ShortNumber(p.command_expiry_s));
  }
  if (p.start_timeout_s > 600.0) {
    Fail(c, "planner.start_timeout_s",
         "expected at most 600 s, got " + ShortNumber(p.start_timeout_s));
  }
  if (p.heading_tolerance_rad >= kPi / 2) {
    Fail(c, "planner.heading_tolerance_rad",
         "expected less than pi/2, got " + ShortNumber(p.heading_tolerance_rad));
  }
}

using CanNodes = std::map<std::pair<std::string, uint32_t>, std::string>;

// Node ids are unique per CAN interface.
void ValidateCanNodes(const TeamConfig& c, const std::string& at, const RobotConfig& r,
                      CanNodes* nodes) {
  for (auto [node, side] : {std::pair{r.can.left_node_id, ".can.left_node_id"},
                            std::pair{r.can.right_node_id, ".can.right_node_id"}}) {
    const auto key = std::make_pair(CanonicalCanBus(r.can.interface), node);
    if (!nodes->emplace(key, at + side).second) {
      Fail(c, at + side,
           "CAN node id " + std::to_string(node) + " on " + r.can.interface +
               " is already used by " + (*nodes)[key]);
    }
  }
}

// A ROS 2 robot is reached only through its namespace: it must have one of its own.
void ValidateRos2Robot(const TeamConfig& c, const std::string& at, const RobotConfig& r,
                       std::map<std::string, std::string>* namespaces) {
  if (r.interface != RobotInterface::kRos2) return;
  if (c.dds.security.enabled) {
    Fail(c, at + ".interface",
         "ros2 cannot be used with dds.security.enabled: a ROS 2 robot's own nodes hold no "
         "identity in haul's security folder (deploy/security/README.md), so they cannot join "
         "the secured domain");
  }
  if (r.ros_namespace.empty()) {
    Fail(c, at + ".ros_namespace",
         "required for interface ros2 (the planner publishes rt/<ros_namespace>/cmd_vel and "
         "reads rt/<ros_namespace>/odom), got none");
  }
  if (!namespaces->emplace(r.ros_namespace, at + ".ros_namespace").second) {
    Fail(c, at + ".ros_namespace",
         "ROS 2 namespace '" + r.ros_namespace + "' is already used by " +
             (*namespaces)[r.ros_namespace]);
  }
}

// With mocap.input ros2 every body name becomes part of a topic name.
void ValidateRos2Mocap(const TeamConfig& c, const std::map<std::string, std::string>& bodies) {
  if (c.mocap.input != PoseSource::kRos2) return;
  if (c.dds.security.enabled) {
    Fail(c, "mocap.input",
         "ros2 cannot be used with dds.security.enabled: a ROS 2 mocap driver holds no identity "
         "in haul's security folder (deploy/security/README.md); use haul-mocap-bridge");
  }
  for (const auto& [body, key] : bodies) {
    if (!IsRosName(body)) {
      Fail(c, key,
           "expected a ROS 2 name (letters, digits and _, not starting with a digit) for "
           "mocap.input ros2, since the pose topic is rt/" +
               (c.mocap.ros_namespace.empty() ? "" : c.mocap.ros_namespace + "/") +
               "<body>/pose; got '" + body + "'");
    }
  }
}

}  // namespace

Schema<Obstacle> ObstacleSchema() {
  Schema<Obstacle> s;
  s.Number("x_m", &Obstacle::x_m, bounds::kPositionM, "centre, world frame", Need::kRequired)
      .Number("y_m", &Obstacle::y_m, bounds::kPositionM, "centre, world frame", Need::kRequired)
      .Number("radius_m", &Obstacle::radius_m, bounds::kRadiusM, "0: a point obstacle");
  return s;
}

Schema<Vec2> OffsetSchema() {
  Schema<Vec2> s;
  s.Number("x_m", &Vec2::x_m, bounds::kOffsetM, "payload frame", Need::kRequired)
      .Number("y_m", &Vec2::y_m, bounds::kOffsetM, "payload frame", Need::kRequired);
  return s;
}

const char* ToString(CanProtocol protocol) { return NameOf(kCanProtocolNames, protocol).data(); }
bool FromString(const std::string& text, CanProtocol* protocol) {
  return FindValue(kCanProtocolNames, text, protocol);
}
const char* ToString(RobotLossPolicy policy) { return NameOf(kRobotLossPolicyNames, policy).data(); }
bool FromString(const std::string& text, RobotLossPolicy* policy) {
  return FindValue(kRobotLossPolicyNames, text, policy);
}
const char* ToString(RobotInterface interface) {
  return NameOf(kRobotInterfaceNames, interface).data();
}
bool FromString(const std::string& text, RobotInterface* interface) {
  return FindValue(kRobotInterfaceNames, text, interface);
}
const char* ToString(PoseSource source) { return NameOf(kPoseSourceNames, source).data(); }
bool FromString(const std::string& text, PoseSource* source) {
  return FindValue(kPoseSourceNames, text, source);
}

std::string CanonicalCanBus(const std::string& spec) {
  const size_t colon = spec.find(':');
  const std::string transport = colon == std::string::npos ? "socketcan" : spec.substr(0, colon);
  const std::string name = colon == std::string::npos ? spec : spec.substr(colon + 1);
  if ((transport != "socketcan" && transport != "unixbus") || name.empty()) return "";
  return transport + ":" + name;
}

const RobotConfig* TeamConfig::FindRobot(uint32_t id) const {
  for (const RobotConfig& r : robots) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

Schema<TeamConfig> TeamSchema() {
  using T = TeamConfig;
  Schema<T> s;
  s.Text("team_name", &T::team_name, "the team's name (participant names, reports)")
      .Custom("payload", ReadPayload, "section", "{mocap_body}", "",
              "payload.mocap_body: rigid-body name of the payload in the mocap stream",
              Need::kRequired)
      .Section("dds", &T::dds, DdsSchema(), "how every process joins DDS")
      .Section("mocap", &T::mocap, MocapSchema(), "how haul-mocap-bridge reaches Motive")
      .List("robots", &T::robots, RobotSchema(), "one entry per robot", Need::kRequired)
      .Section("planner", &T::planner, PlannerSchema(), "haul-planner", Need::kRequired)
      .List("obstacles", &T::obstacles, ObstacleSchema(), "discs the payload must avoid");
  return s;
}

TeamConfig ParseTeamConfig(const std::string& yaml_text, const std::string& source_name) {
  const YamlNode root = YamlNode::LoadString(yaml_text, source_name);
  TeamConfig c;
  TeamSchema().ReadInto(root, &c);
  c.source = source_name;
  if (root.Has("mocap")) CheckPorts(root, c.mocap);
  c.dds.profiles_file = ResolveRelativeTo(source_name, c.dds.profiles_file);
  c.dds.security.dir = ResolveRelativeTo(source_name, c.dds.security.dir);
  CheckSecurityFolder(c);
  Validate(c);
  return c;
}

std::vector<FieldDoc> TeamConfigFields() { return TeamSchema().Document(); }

TeamConfig LoadTeamConfig(const std::string& file_path) {
  return ParseTeamConfig(ReadConfigFile(file_path), file_path);
}

void Validate(const TeamConfig& c) {
  if (c.robots.empty()) Fail(c, "robots", "expected at least one robot, got none");
  std::map<uint32_t, size_t> ids;
  std::map<std::string, std::string> bodies{{c.payload_mocap_body, "payload.mocap_body"}};
  CanNodes nodes;
  std::map<std::string, std::string> namespaces;
  for (size_t i = 0; i < c.robots.size(); ++i) {
    const RobotConfig& r = c.robots[i];
    const std::string at = "robots[" + std::to_string(i) + "]";
    if (!ids.emplace(r.id, i).second) {
      Fail(c, at + ".id",
           "duplicate robot id " + std::to_string(r.id) + " (also robots[" +
               std::to_string(ids[r.id]) + "].id)");
    }
    if (!bodies.emplace(r.mocap_body, at + ".mocap_body").second) {
      Fail(c, at + ".mocap_body",
           "mocap body '" + r.mocap_body + "' is already used by " + bodies[r.mocap_body]);
    }
    ValidateRobotBounds(c, at, r);
    // A ROS 2 robot's motors belong to its own base driver; its can keys, if any, only tell
    // haul-sim how to simulate them.
    if (r.interface == RobotInterface::kHaul) ValidateCanNodes(c, at, r, &nodes);
    ValidateRos2Robot(c, at, r, &namespaces);
    const double top_speed = r.max_wheel_speed_radps * r.wheel_radius_m;
    if (r.max_linear_mps > top_speed + 1e-9) {
      Fail(c, at + ".max_linear_mps",
           "expected at most max_wheel_speed_radps * wheel_radius_m = " + ShortNumber(top_speed) +
               ", got " + ShortNumber(r.max_linear_mps));
    }
    if (r.cmd_timeout_s > 2.0) {
      Fail(c, at + ".cmd_timeout_s",
           "expected at most 2 s (a robot must stop soon after commands stop), got " +
               ShortNumber(r.cmd_timeout_s));
    }
    ValidateAgent(c, at, r);
  }
  if (c.planner.mocap_timeout_s * c.planner.control_rate_hz < 1.0) {
    Fail(c, "planner.mocap_timeout_s",
         "expected at least one control period (" + ShortNumber(1.0 / c.planner.control_rate_hz) +
             " s), got " + ShortNumber(c.planner.mocap_timeout_s));
  }
  ValidateOnlineLoop(c);
  ValidateRos2Mocap(c, bodies);
}

dds::ParticipantOptions ParticipantOptionsFor(const TeamConfig& team, const std::string& role,
                                              const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = team.dds.domain_id;
  o.profiles_file = team.dds.profiles_file;
  o.participant_profile = team.dds.participant_profile;
  o.name = name;
  o.security.enabled = team.dds.security.enabled;
  o.security.dir = team.dds.security.dir;
  o.security.role = role;
  o.security.stuck_handshake_s = team.dds.security.restart_stuck_handshake_s;
  return o;
}

}  // namespace haul
