#include "haul/common/team_config.h"

#include <fstream>
#include <map>

#include "haul/common/bounds.h"
#include "haul/common/dds_security.h"
#include "haul/common/schema.h"
#include "haul/common/yaml_config.h"
#include "team_schema.h"

namespace haul {
namespace {

[[noreturn]] void Fail(const TeamConfig& c, const std::string& key, const std::string& what) {
  throw ConfigError(c.source + ": " + key + ": " + what);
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
