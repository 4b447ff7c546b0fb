#include "haul/common/team_config.h"

#include <arpa/inet.h>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "haul/common/bounds.h"
#include "haul/common/dds_security.h"
#include "haul/common/yaml_config.h"

namespace haul {
namespace {

[[noreturn]] void Fail(const TeamConfig& c, const std::string& key, const std::string& what) {
  throw ConfigError(c.source + ": " + key + ": " + what);
}

uint32_t NodeId(const YamlNode& n) {
  const int64_t id = n.AsInteger();
  if (id < 0 || id > 63) n.Fail("expected a CAN node id in 0..63, got " + n.Describe());
  return static_cast<uint32_t>(id);
}

int Direction(const YamlNode& n) {
  const int64_t d = n.AsInteger();
  if (d != 1 && d != -1) n.Fail("expected 1 or -1, got " + n.Describe());
  return static_cast<int>(d);
}

CanConfig ParseCan(const YamlNode& n) {
  n.ExpectKeys({"interface", "left_node_id", "right_node_id", "protocol"});
  CanConfig c;
  if (n.Has("interface")) {
    const YamlNode i = n.Child("interface");
    c.interface = i.AsString();
    if (CanonicalCanBus(c.interface).empty()) {
      i.Fail("expected a CAN bus IFACE, socketcan:IFACE or unixbus:NAME, got " + i.Describe());
    }
  }
  if (n.Has("left_node_id")) c.left_node_id = NodeId(n.Child("left_node_id"));
  if (n.Has("right_node_id")) c.right_node_id = NodeId(n.Child("right_node_id"));
  if (n.Has("protocol")) {
    const YamlNode p = n.Child("protocol");
    if (!FromString(p.AsString(), &c.protocol)) {
      p.Fail("expected a motor-controller protocol (odrive_cansimple), got " + p.Describe());
    }
  }
  return c;
}

AgentSettings ParseAgent(const YamlNode& n) {
  n.ExpectKeys({"control_rate_hz", "max_wheel_accel_radps2", "stop_ramp_s", "idle_timeout_s",
                "heartbeat_timeout_s", "start_timeout_s", "realtime_priority", "lock_memory"});
  AgentSettings a;
  a.control_rate_hz = n.BoundedOr("control_rate_hz", bounds::kAgentRateHz, a.control_rate_hz);
  a.max_wheel_accel_radps2 =
      n.BoundedOr("max_wheel_accel_radps2", bounds::kWheelAccelRadps2, a.max_wheel_accel_radps2);
  a.stop_ramp_s = n.BoundedOr("stop_ramp_s", bounds::kShortTimeS, a.stop_ramp_s);
  a.idle_timeout_s = n.BoundedOr("idle_timeout_s", bounds::kTimeoutS, a.idle_timeout_s);
  a.heartbeat_timeout_s =
      n.BoundedOr("heartbeat_timeout_s", bounds::kTimeoutS, a.heartbeat_timeout_s);
  a.start_timeout_s = n.BoundedOr("start_timeout_s", bounds::kTimeoutS, a.start_timeout_s);
  a.realtime_priority = static_cast<int>(
      n.Has("realtime_priority") ? n.Child("realtime_priority").AsBoundedInteger(bounds::kRealtimePriority)
                                 : a.realtime_priority);
  a.lock_memory = n.BoolOr("lock_memory", a.lock_memory);
  return a;
}

// A ROS 2 name of one or more tokens ("tb3_1", "lab/tb3_1"), as rcl accepts inside a topic
// name: letters, digits and '_', tokens separated by single '/', no token starting with a digit.
bool IsRosName(const std::string& text) {
  static const std::regex kName("[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*");
  return std::regex_match(text, kName);
}

// A namespace from the file, with one leading '/' dropped (ROS writes "/tb3_1").
std::string RosNamespace(const YamlNode& n) {
  std::string text = n.AsString();
  if (text.size() > 1 && text[0] == '/') text.erase(0, 1);
  if (!IsRosName(text)) {
    n.Fail(
        "expected a ROS 2 namespace (tokens of letters, digits and _ separated by /, none "
        "starting with a digit, e.g. tb3_1), got " +
        n.Describe());
  }
  return text;
}

std::optional<Vec2> ParseFormation(const YamlNode& n) {
  if (n.IsScalar() && n.AsString() == "auto") return std::nullopt;
  if (!n.IsMap()) n.Fail("expected 'auto' or {x_m: .., y_m: ..}, got " + n.Describe());
  n.ExpectKeys({"x_m", "y_m"});
  return Vec2{n.Bounded("x_m", bounds::kOffsetM), n.Bounded("y_m", bounds::kOffsetM)};
}

RobotConfig ParseRobot(const YamlNode& n) {
  n.ExpectKeys({"id", "mocap_body", "formation", "can", "wheel_radius_m", "wheel_separation_m",
                "gear_ratio", "left_direction", "right_direction", "max_wheel_speed_radps",
                "max_linear_mps", "max_angular_radps", "cmd_timeout_s", "interface",
                "ros_namespace", "agent"});
  RobotConfig r;
  const YamlNode id = n.Child("id");
  if (id.AsInteger() < 1 || id.AsInteger() > 65535) {
    id.Fail("expected a robot id in 1..65535, got " + id.Describe());
  }
  r.id = static_cast<uint32_t>(id.AsInteger());
  r.mocap_body = n.String("mocap_body");
  r.formation_m = ParseFormation(n.Child("formation"));
  if (n.Has("can")) r.can = ParseCan(n.Child("can"));
  r.wheel_radius_m = n.BoundedOr("wheel_radius_m", bounds::kWheelRadiusM, r.wheel_radius_m);
  r.wheel_separation_m =
      n.BoundedOr("wheel_separation_m", bounds::kWheelSeparationM, r.wheel_separation_m);
  r.gear_ratio = n.BoundedOr("gear_ratio", bounds::kGearRatio, r.gear_ratio);
  if (n.Has("left_direction")) r.left_direction = Direction(n.Child("left_direction"));
  if (n.Has("right_direction")) r.right_direction = Direction(n.Child("right_direction"));
  r.max_wheel_speed_radps =
      n.BoundedOr("max_wheel_speed_radps", bounds::kWheelSpeedRadps, r.max_wheel_speed_radps);
  r.max_linear_mps = n.BoundedOr("max_linear_mps", bounds::kLinearSpeedMps, r.max_linear_mps);
  r.max_angular_radps =
      n.BoundedOr("max_angular_radps", bounds::kAngularSpeedRadps, r.max_angular_radps);
  r.cmd_timeout_s = n.BoundedOr("cmd_timeout_s", bounds::kTimeoutS, r.cmd_timeout_s);
  if (n.Has("interface")) {
    const YamlNode v = n.Child("interface");
    if (!FromString(v.AsString(), &r.interface)) {
      v.Fail("expected haul (a haul-agent) or ros2 (the robot's own ROS 2 base driver), got " +
             v.Describe());
    }
  }
  if (n.Has("ros_namespace")) r.ros_namespace = RosNamespace(n.Child("ros_namespace"));
  if (n.Has("agent")) r.agent = ParseAgent(n.Child("agent"));
  return r;
}

std::string PresetName(const YamlNode& n) {
  const std::string name = n.AsString();
  std::string known;
  for (const char* p : kPlannerPresetNames) {
    if (name == p) return name;
    known += (known.empty() ? "" : " or ") + std::string(p);
  }
  n.Fail("expected a planner preset (" + known + "), got " + n.Describe());
}

// haul-planner's online-loop keys.
void ParseOnlineLoop(const YamlNode& n, PlannerSettings* p) {
  p->start_timeout_s = n.BoundedOr("start_timeout_s", bounds::kTimeoutS, p->start_timeout_s);
  if (n.Has("on_robot_loss")) {
    const YamlNode v = n.Child("on_robot_loss");
    if (!FromString(v.AsString(), &p->on_robot_loss)) {
      v.Fail("expected stop, replan or wait, got " + v.Describe());
    }
  }
  p->heading_tolerance_rad =
      n.BoundedOr("heading_tolerance_rad", bounds::kHeadingToleranceRad, p->heading_tolerance_rad);
  p->heading_gain = n.BoundedOr("heading_gain", bounds::kGainPerS, p->heading_gain);
  p->along_track_gain = n.BoundedOr("along_track_gain", bounds::kGainPerS, p->along_track_gain);
  p->command_expiry_s = n.BoundedOr("command_expiry_s", bounds::kTimeoutS, p->command_expiry_s);
  p->goal_hold_s = n.BoundedOr("goal_hold_s", bounds::kShortTimeS, p->goal_hold_s);
}

PlannerSettings ParsePlanner(const YamlNode& n) {
  n.ExpectKeys({"control_rate_hz", "steps", "step_time_s", "preset", "goal", "goal_tolerance_m",
                "system_radius_m", "safety_margin_m", "mocap_timeout_s", "formation_tolerance_m",
                "robot_status_timeout_s", "start_timeout_s", "on_robot_loss",
                "heading_tolerance_rad", "heading_gain", "along_track_gain", "command_expiry_s",
                "goal_hold_s"});
  PlannerSettings p;
  p.control_rate_hz = n.BoundedOr("control_rate_hz", bounds::kPlannerRateHz, p.control_rate_hz);
  if (n.Has("steps")) {
    const YamlNode s = n.Child("steps");
    if (s.AsInteger() < 1 || s.AsInteger() > 100000) {
      s.Fail("expected an integer in 1..100000, got " + s.Describe());
    }
    p.steps = static_cast<int>(s.AsInteger());
  }
  p.step_time_s = n.BoundedOr("step_time_s", bounds::kStepTimeS, p.step_time_s);
  if (n.Has("preset")) p.preset = PresetName(n.Child("preset"));
  const std::vector<double> g =
      n.Child("goal").AsBoundedNumbers({bounds::kPositionM, bounds::kPositionM, bounds::kAngleRad});
  p.goal = {g[0], g[1], WrapAngle(g[2])};
  p.goal_tolerance_m = n.BoundedOr("goal_tolerance_m", bounds::kToleranceM, p.goal_tolerance_m);
  p.system_radius_m = n.BoundedOr("system_radius_m", bounds::kSystemRadiusM, p.system_radius_m);
  p.safety_margin_m = n.BoundedOr("safety_margin_m", bounds::kMarginM, p.safety_margin_m);
  p.mocap_timeout_s = n.BoundedOr("mocap_timeout_s", bounds::kTimeoutS, p.mocap_timeout_s);
  p.formation_tolerance_m =
      n.BoundedOr("formation_tolerance_m", bounds::kToleranceM, p.formation_tolerance_m);
  p.robot_status_timeout_s =
      n.BoundedOr("robot_status_timeout_s", bounds::kTimeoutS, p.robot_status_timeout_s);
  ParseOnlineLoop(n, &p);
  return p;
}

Obstacle ParseObstacle(const YamlNode& n) {
  n.ExpectKeys({"x_m", "y_m", "radius_m"});
  return {n.Bounded("x_m", bounds::kPositionM), n.Bounded("y_m", bounds::kPositionM),
          n.BoundedOr("radius_m", bounds::kRadiusM, 0.0)};
}

DdsSecuritySettings ParseSecurity(const YamlNode& n) {
  n.ExpectKeys({"enabled", "dir", "restart_stuck_handshake_s"});
  DdsSecuritySettings s;
  if (n.Has("enabled")) s.enabled = n.Child("enabled").AsBool();
  s.dir = n.StringOr("dir", s.dir);
  if (s.dir.empty()) n.Child("dir").Fail("expected a folder, got ''");
  if (const auto t = n.OptionalChild("restart_stuck_handshake_s")) {
    s.restart_stuck_handshake_s = t->AsBounded(bounds::kStuckHandshakeS);
    if (s.restart_stuck_handshake_s != 0.0 && s.restart_stuck_handshake_s < 1.0) {
      t->Fail("expected 0 (off) or 1..60 s, got " + t->Describe());
    }
  }
  return s;
}

DdsSettings ParseDds(const YamlNode& n) {
  n.ExpectKeys({"domain_id", "profiles_file", "participant_profile", "security"});
  DdsSettings d;
  if (n.Has("domain_id")) {
    const YamlNode id = n.Child("domain_id");
    if (id.AsInteger() < 0 || id.AsInteger() > 232) {
      id.Fail("expected a DDS domain id in 0..232, got " + id.Describe());
    }
    d.domain_id = static_cast<uint32_t>(id.AsInteger());
  }
  d.profiles_file = n.StringOr("profiles_file", d.profiles_file);
  d.participant_profile = n.StringOr("participant_profile", d.participant_profile);
  if (d.participant_profile.empty()) {
    n.Child("participant_profile").Fail("expected a participant profile name, got ''");
  }
  if (n.Has("security")) d.security = ParseSecurity(n.Child("security"));
  return d;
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

std::string Ipv4(const YamlNode& n) {
  const std::string text = n.AsString();
  in_addr addr{};
  if (inet_pton(AF_INET, text.c_str(), &addr) != 1) {
    n.Fail("expected an IPv4 address (a.b.c.d), got " + n.Describe());
  }
  return text;
}

uint32_t UdpPort(const YamlNode& n) {
  const int64_t port = n.AsInteger();
  if (port < 1 || port > 65535) n.Fail("expected a UDP port in 1..65535, got " + n.Describe());
  return static_cast<uint32_t>(port);
}

std::string MocapSource(const YamlNode& s) {
  const std::regex kSource("natnet:multicast|natnet:unicast(:.+)?|pcap:.+|csv:.+");
  if (!std::regex_match(s.AsString(), kSource)) {
    s.Fail("expected natnet:multicast, natnet:unicast[:HOST], pcap:FILE or csv:FILE, got " +
           s.Describe());
  }
  return s.AsString();
}

std::string NatNetVersionText(const YamlNode& v) {
  const std::regex kVersion("auto|[34]\\.[0-9]{1,3}(\\.[0-9]{1,3}){0,2}");
  if (!std::regex_match(v.AsString(), kVersion)) {
    v.Fail("expected auto or a NatNet version 3.x / 4.x such as 4.1, got " + v.Describe());
  }
  return v.AsString();
}

void ParseMocapNetwork(const YamlNode& n, MocapSettings* m) {
  if (n.Has("server_address")) m->server_address = Ipv4(n.Child("server_address"));
  if (n.Has("local_address")) m->local_address = Ipv4(n.Child("local_address"));
  if (n.Has("multicast_group")) {
    const YamlNode g = n.Child("multicast_group");
    m->multicast_group = Ipv4(g);
    const int first = std::stoi(m->multicast_group);
    if (first < 224 || first > 239) {
      g.Fail("expected a multicast group in 224.0.0.0..239.255.255.255, got " + g.Describe());
    }
  }
  if (n.Has("command_port")) m->command_port = UdpPort(n.Child("command_port"));
  if (n.Has("data_port")) m->data_port = UdpPort(n.Child("data_port"));
  if (m->command_port == m->data_port) {
    n.Child(n.Has("data_port") ? "data_port" : "command_port")
        .Fail("expected command_port and data_port to differ, both are " +
              std::to_string(m->data_port));
  }
}

MocapSettings ParseMocap(const YamlNode& n) {
  n.ExpectKeys({"source", "up_axis", "server_address", "local_address", "multicast_group",
                "command_port", "data_port", "natnet_version", "stream_timeout_s",
                "keepalive_interval_s", "input", "ros_namespace"});
  MocapSettings m;
  if (n.Has("source")) m.source = MocapSource(n.Child("source"));
  if (n.Has("up_axis")) {
    const YamlNode u = n.Child("up_axis");
    m.up_axis = u.AsString();
    if (m.up_axis != "y" && m.up_axis != "z") u.Fail("expected y or z, got " + u.Describe());
  }
  ParseMocapNetwork(n, &m);
  if (n.Has("natnet_version")) m.natnet_version = NatNetVersionText(n.Child("natnet_version"));
  m.stream_timeout_s = n.BoundedOr("stream_timeout_s", bounds::kTimeoutS, m.stream_timeout_s);
  m.keepalive_interval_s =
      n.BoundedOr("keepalive_interval_s", bounds::kPeriodS, m.keepalive_interval_s);
  if (n.Has("input")) {
    const YamlNode v = n.Child("input");
    if (!FromString(v.AsString(), &m.input)) {
      v.Fail("expected bridge (haul-mocap-bridge) or ros2 (PoseStamped topics), got " +
             v.Describe());
    }
  }
  if (n.Has("ros_namespace")) m.ros_namespace = RosNamespace(n.Child("ros_namespace"));
  return m;
}

// The bounds table again, for a config made in code rather than loaded: what the agent turns
// into wheel speeds must be within it whatever its origin.
void ValidateRobotBounds(const TeamConfig& c, const std::string& at, const RobotConfig& r) {
  const struct {
    const char* key;
    double value;
    Bound bound;
  } kChecks[] = {
      {".wheel_radius_m", r.wheel_radius_m, bounds::kWheelRadiusM},
      {".wheel_separation_m", r.wheel_separation_m, bounds::kWheelSeparationM},
      {".gear_ratio", r.gear_ratio, bounds::kGearRatio},
      {".max_wheel_speed_radps", r.max_wheel_speed_radps, bounds::kWheelSpeedRadps},
      {".max_linear_mps", r.max_linear_mps, bounds::kLinearSpeedMps},
      {".max_angular_radps", r.max_angular_radps, bounds::kAngularSpeedRadps},
      {".cmd_timeout_s", r.cmd_timeout_s, bounds::kTimeoutS},
      {".agent.control_rate_hz", r.agent.control_rate_hz, bounds::kAgentRateHz},
      {".agent.max_wheel_accel_radps2", r.agent.max_wheel_accel_radps2, bounds::kWheelAccelRadps2},
      {".agent.stop_ramp_s", r.agent.stop_ramp_s, bounds::kShortTimeS},
      {".agent.idle_timeout_s", r.agent.idle_timeout_s, bounds::kTimeoutS},
      {".agent.heartbeat_timeout_s", r.agent.heartbeat_timeout_s, bounds::kTimeoutS},
      {".agent.start_timeout_s", r.agent.start_timeout_s, bounds::kTimeoutS},
  };
  for (const auto& check : kChecks) {
    const std::string error = BoundError(check.value, check.bound);
    if (!error.empty()) Fail(c, at + check.key, error);
  }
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

const char* ToString(CanProtocol protocol) {
  switch (protocol) {
    case CanProtocol::kOdriveCanSimple:
      return "odrive_cansimple";
  }
  return "unknown";
}

bool FromString(const std::string& text, CanProtocol* protocol) {
  for (CanProtocol p : {CanProtocol::kOdriveCanSimple}) {
    if (text == ToString(p)) {
      *protocol = p;
      return true;
    }
  }
  return false;
}

const char* ToString(RobotLossPolicy policy) {
  switch (policy) {
    case RobotLossPolicy::kStop:
      return "stop";
    case RobotLossPolicy::kReplan:
      return "replan";
    case RobotLossPolicy::kWait:
      return "wait";
  }
  return "unknown";
}

bool FromString(const std::string& text, RobotLossPolicy* policy) {
  for (RobotLossPolicy p :
       {RobotLossPolicy::kStop, RobotLossPolicy::kReplan, RobotLossPolicy::kWait}) {
    if (text == ToString(p)) {
      *policy = p;
      return true;
    }
  }
  return false;
}

const char* ToString(RobotInterface interface) {
  switch (interface) {
    case RobotInterface::kHaul:
      return "haul";
    case RobotInterface::kRos2:
      return "ros2";
  }
  return "unknown";
}

bool FromString(const std::string& text, RobotInterface* interface) {
  for (RobotInterface i : {RobotInterface::kHaul, RobotInterface::kRos2}) {
    if (text == ToString(i)) {
      *interface = i;
      return true;
    }
  }
  return false;
}

const char* ToString(PoseSource source) {
  switch (source) {
    case PoseSource::kBridge:
      return "bridge";
    case PoseSource::kRos2:
      return "ros2";
  }
  return "unknown";
}

bool FromString(const std::string& text, PoseSource* source) {
  for (PoseSource p : {PoseSource::kBridge, PoseSource::kRos2}) {
    if (text == ToString(p)) {
      *source = p;
      return true;
    }
  }
  return false;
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

TeamConfig ParseTeamConfig(const std::string& yaml_text, const std::string& source_name) {
  const YamlNode root = YamlNode::LoadString(yaml_text, source_name);
  root.ExpectKeys({"team_name", "payload", "dds", "mocap", "robots", "planner", "obstacles"});
  TeamConfig c;
  c.source = source_name;
  c.team_name = root.StringOr("team_name", c.team_name);
  const YamlNode payload = root.Child("payload");
  payload.ExpectKeys({"mocap_body"});
  c.payload_mocap_body = payload.String("mocap_body");
  if (root.Has("dds")) c.dds = ParseDds(root.Child("dds"));
  c.dds.profiles_file = ResolveRelativeTo(source_name, c.dds.profiles_file);
  c.dds.security.dir = ResolveRelativeTo(source_name, c.dds.security.dir);
  CheckSecurityFolder(c);
  if (root.Has("mocap")) c.mocap = ParseMocap(root.Child("mocap"));
  for (const YamlNode& r : root.Child("robots").Elements()) c.robots.push_back(ParseRobot(r));
  c.planner = ParsePlanner(root.Child("planner"));
  if (root.Has("obstacles")) {
    for (const YamlNode& o : root.Child("obstacles").Elements()) {
      c.obstacles.push_back(ParseObstacle(o));
    }
  }
  Validate(c);
  return c;
}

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
