#pragma once
// Pieces of the online controller that read its inputs: mocap measurement, staleness and the
// health of each robot. Internal to haul_planner_online; messages here end up in the log and in
// the exit line, so each names the robot, the body and the numbers involved.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/common/team_config.h"
#include "haul/planner/online.h"

namespace haul::planner::internal {

struct Measurement {
  bool ok = false;
  std::string problem;      // when !ok: which body is missing or not tracked
  Pose2 X_WP;               // payload (centroid) pose
  std::vector<Pose2> X_WR;  // one per robot, in the order given to Measure
  uint64_t frame_number = 0;
};

// Yaw about z of a unit quaternion (the bridge has already put poses in W).
double YawFromQuaternion(double qx, double qy, double qz, double qw);

// Poses of the payload and of `robots` from the latest frame. Not ok when a body is absent or
// not tracked, or its pose is not finite.
Measurement Measure(const std::string& payload_body, const std::vector<const RobotConfig*>& robots,
                    const MocapInput& mocap);

// Empty when the latest frame arrived within timeout_s of now; else why not.
std::string MocapStale(const MocapInput& mocap, int64_t now_ns, double timeout_s);

// What should be sending the poses: "haul-mocap-bridge", or for mocap.input ros2 "the ROS 2
// mocap driver (rt/vrpn/<body>/pose)".
std::string PoseSourceHint(const TeamConfig& config);

// Names of the bodies (payload and robots) that are not tracked in a fresh frame; every body
// when there is no fresh frame.
std::vector<std::string> MissingBodies(const std::string& payload_body,
                                       const std::vector<const RobotConfig*>& robots,
                                       const MocapInput& mocap, int64_t now_ns, double timeout_s);

// Empty when the robot's agent is alive (status within robot_status_timeout_s) and reports no
// fault (msg::ReportsRobotFault); else why.
std::string RobotProblem(const RobotConfig& robot, const OnlineInputs& in, int64_t now_ns,
                         const PlannerSettings& settings);
// RobotProblem, and the agent must have left kStarting.
std::string StartProblem(const RobotConfig& robot, const OnlineInputs& in, int64_t now_ns,
                         const PlannerSettings& settings);

std::string FormationMismatch(const RobotConfig& robot, const Vec2& measured_P, double distance_m,
                              double tolerance_m);

std::string Join(const std::vector<std::string>& parts, const std::string& separator);
// `value` with `digits` decimals, for messages ("0.150").
std::string Fixed(double value, int digits);

// The fields of PlanStatus every tick sets, whatever the state.
void FillStatus(OnlineState state, const std::string& reason, int total_steps, int64_t wall_ns,
                uint64_t frame_number, msg::PlanStatus* status);

}  // namespace haul::planner::internal
