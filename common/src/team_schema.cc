// The team file's schema (team_config.h's loader reads with it): every key, its bound, its
// default and its meaning, in one table per section.
#include "team_schema.h"

#include <arpa/inet.h>

#include <regex>
#include <string>

#include "haul/common/bounds.h"
#include "haul/common/yaml_config.h"

namespace haul {
namespace {

constexpr Bound kPlannerSteps{1, 100000, "steps"};

template <class T>
using Member = std::string T::*;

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

}  // namespace

bool IsRosName(const std::string& text) {
  static const std::regex kName("[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*");
  return std::regex_match(text, kName);
}

namespace {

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

}  // namespace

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

namespace {

// A text that must be one of `names` (a planner preset, a planning method): "expected a WHAT
// (a or b), got 'c'".
template <class T, size_t n_names>
typename Schema<T>::Reader OneOfNames(Member<T> m, const char* const (&names)[n_names],
                                      const char* what) {
  return [m, &names, what](const YamlNode& n, T* t) {
    const std::string name = n.AsString();
    std::string known;
    for (const char* p : names) {
      if (name == p) {
        t->*m = name;
        return;
      }
      known += (known.empty() ? "" : " or ") + std::string(p);
    }
    n.Fail(std::string("expected ") + what + " (" + known + "), got " + n.Describe());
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
      .Custom("preset", OneOfNames<P>(&P::preset, kPlannerPresetNames, "a planner preset"),
              "one of", "paper-table, reference-code", "paper-table",
              "noise preset (bench/scenarios/README.md)")
      .Custom("method", OneOfNames<P>(&P::method, kPlannerMethodNames, "a planning method"),
              "one of", "fg, mpc-c-g, mpc-c-gf, mpc-p-g, mpc-p-gf", "fg",
              "what plans each tick: MR.CAP's factor graph or a paper baseline (MPC-C / MPC-P, "
              "gradient-based or gradient-free)")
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

}  // namespace haul
