#include <cmath>
#include <cstdio>

#include "haul/idl/ros2_messages.h"
#include "haul/planner/ros2_adapters.h"
#include "online_internal.h"

namespace haul::planner::internal {
namespace {

const msg::MocapRigidBody* FindBody(const msg::MocapFrame& frame, const std::string& name) {
  for (const msg::MocapRigidBody& b : frame.bodies) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

// Empty when `name` is tracked in `frame` with a finite pose, which goes to X_W.
std::string ReadBody(const msg::MocapFrame& frame, const std::string& name, Pose2* X_W) {
  const msg::MocapRigidBody* b = FindBody(frame, name);
  if (b == nullptr) return "mocap body '" + name + "' is not in the stream";
  if (!b->tracking_valid) return "mocap body '" + name + "' is not tracked";
  *X_W = {b->x_m, b->y_m, YawFromQuaternion(b->qx, b->qy, b->qz, b->qw)};
  if (!IsFinite(*X_W)) return "mocap body '" + name + "' has a non-finite pose";
  return "";
}

std::string FaultText(const msg::RobotStatus& s) {
  char bits[16];
  std::snprintf(bits, sizeof(bits), "0x%x", s.fault_bits);
  return std::string("state ") + msg::ToString(s.state) + ", fault bits " + bits;
}

}  // namespace

double YawFromQuaternion(double qx, double qy, double qz, double qw) {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

Measurement Measure(const std::string& payload_body, const std::vector<const RobotConfig*>& robots,
                    const MocapInput& mocap) {
  Measurement m;
  if (!mocap.has_frame) {
    m.problem = "no mocap frame received yet";
    return m;
  }
  m.frame_number = mocap.frame.frame_number;
  m.problem = ReadBody(mocap.frame, payload_body, &m.X_WP);
  m.X_WR.resize(robots.size());
  for (size_t i = 0; i < robots.size() && m.problem.empty(); ++i) {
    m.problem = ReadBody(mocap.frame, robots[i]->mocap_body, &m.X_WR[i]);
  }
  m.ok = m.problem.empty();
  return m;
}

std::string MocapStale(const MocapInput& mocap, int64_t now_ns, double timeout_s) {
  if (!mocap.has_frame) return "no mocap frame received yet";
  const double age_s = static_cast<double>(now_ns - mocap.received_ns) * 1e-9;
  if (age_s <= timeout_s) return "";
  return "mocap stalled: last frame " + std::to_string(mocap.frame.frame_number) + " is " +
         Fixed(age_s, 3) + " s old (mocap_timeout_s " + Fixed(timeout_s, 3) + ")";
}

std::string PoseSourceHint(const TeamConfig& config) {
  if (config.mocap.input == PoseSource::kBridge) return "haul-mocap-bridge";
  return "the ROS 2 mocap driver (" + msg::ros2::PoseTopic(config.mocap.ros_namespace, "<body>") +
         ")";
}

std::vector<std::string> MissingBodies(const std::string& payload_body,
                                       const std::vector<const RobotConfig*>& robots,
                                       const MocapInput& mocap, int64_t now_ns, double timeout_s) {
  const bool fresh = MocapStale(mocap, now_ns, timeout_s).empty();
  std::vector<std::string> names{payload_body};
  for (const RobotConfig* r : robots) names.push_back(r->mocap_body);
  std::vector<std::string> missing;
  for (const std::string& name : names) {
    Pose2 unused;
    if (!fresh || !ReadBody(mocap.frame, name, &unused).empty()) missing.push_back(name);
  }
  return missing;
}

std::string RobotProblem(const RobotConfig& robot, const OnlineInputs& in, int64_t now_ns,
                         const PlannerSettings& settings) {
  const std::string who = "robot " + std::to_string(robot.id);
  // A ROS 2 robot's status is its base driver's Odometry (ros2_adapters.h).
  const bool ros2 = robot.interface == RobotInterface::kRos2;
  const std::string source =
      ros2 ? "Odometry on " + msg::ros2::OdomTopic(robot.ros_namespace) : "RobotStatus";
  const auto it = in.statuses.find(robot.id);
  if (it == in.statuses.end()) {
    return who + ": no " + source + " received (is its " +
           (ros2 ? "ROS 2 base driver" : "haul-agent") + " running?)";
  }
  const double age_s = static_cast<double>(now_ns - it->second.received_ns) * 1e-9;
  if (age_s > settings.robot_status_timeout_s) {
    return who + ": no " + source + " for " + Fixed(age_s, 3) + " s (robot_status_timeout_s " +
           Fixed(settings.robot_status_timeout_s, 3) + ")";
  }
  const msg::RobotStatus& s = it->second.status;
  if (ros2 && s.state == msg::AgentState::kFault) {  // FollowCheck (ros2_adapters.h)
    return who + ": its ROS 2 base does not follow " + msg::ros2::CmdVelTopic(robot.ros_namespace) +
           " (its odometry has not moved as " + "commanded for " +
           Fixed(FollowCheck::kFollowWindowS, 1) + " s)";
  }
  if (msg::ReportsRobotFault(s)) {
    return who + ": agent reports a fault (" + FaultText(s) + ")";
  }
  return "";
}

std::string StartProblem(const RobotConfig& robot, const OnlineInputs& in, int64_t now_ns,
                         const PlannerSettings& settings) {
  const std::string problem = RobotProblem(robot, in, now_ns, settings);
  if (!problem.empty()) return problem;
  const msg::RobotStatus& s = in.statuses.at(robot.id).status;
  if (robot.interface == RobotInterface::kRos2 && s.state == msg::AgentState::kStarting) {
    return "robot " + std::to_string(robot.id) + ": nothing subscribes " +
           msg::ros2::CmdVelTopic(robot.ros_namespace) +
           " yet (is its ROS 2 base driver running? discovery can take seconds)";
  }
  if (s.state != msg::AgentState::kIdle && s.state != msg::AgentState::kActive) {
    return "robot " + std::to_string(robot.id) + ": agent not ready (" + FaultText(s) + ")";
  }
  return "";
}

std::string FormationMismatch(const RobotConfig& robot, const Vec2& measured_P, double distance_m,
                              double tolerance_m) {
  return "formation check failed: robot " + std::to_string(robot.id) + " ('" + robot.mocap_body +
         "') is " + Fixed(distance_m, 3) + " m from its configured offset (" +
         Fixed(robot.formation_m->x_m, 3) + ", " + Fixed(robot.formation_m->y_m, 3) +
         ") in the payload frame, measured (" + Fixed(measured_P.x_m, 3) + ", " +
         Fixed(measured_P.y_m, 3) + "); formation_tolerance_m is " + Fixed(tolerance_m, 3);
}

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string text;
  for (size_t i = 0; i < parts.size(); ++i) text += (i ? separator : "") + parts[i];
  return text;
}

void FillStatus(OnlineState state, const std::string& reason, int total_steps, int64_t wall_ns,
                uint64_t frame_number, msg::PlanStatus* status) {
  status->created_at_ns = wall_ns;
  status->total_steps = static_cast<uint32_t>(total_steps);
  status->mocap_frame_number = frame_number;
  status->detail = std::string(ToString(state)) + (reason.empty() ? "" : ": ") + reason;
  if (state == OnlineState::kGoal) status->termination = msg::PlanTermination::kGoalReached;
  if (state != OnlineState::kRunning) status->horizon_poses.clear();
}

}  // namespace haul::planner::internal
