#include "haul/planner/ros2_adapters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "haul/common/diff_drive.h"
#include "online_internal.h"

namespace haul::planner {

msg::ros2::Twist TwistForCommand(const msg::RobotCommand& command) {
  msg::ros2::Twist t;
  if (command.mode == msg::RobotMode::kStop) return t;
  t.linear.x = command.twist.linear_mps;
  t.angular.z = command.twist.angular_radps;
  return t;
}

std::string StatusFromOdometry(const RobotConfig& robot, const msg::ros2::Odometry& odometry,
                               msg::RobotStatus* status) {
  std::string problem = msg::ros2::CheckOdometry(odometry);
  if (!problem.empty()) return problem;
  const msg::ros2::Pose& pose = odometry.pose.pose;
  const msg::ros2::Twist& twist = odometry.twist.twist;
  const WheelSpeeds wheels = TwistToWheels({twist.linear.x, twist.angular.z},
                                           {robot.wheel_radius_m, robot.wheel_separation_m});
  msg::RobotStatus s;
  s.robot_id = robot.id;
  s.created_at_ns = msg::ros2::NsFromTime(odometry.header.stamp);
  s.state = msg::AgentState::kActive;
  s.fault_bits = msg::kFaultNone;
  s.left_wheel_radps = wheels.left_radps;
  s.right_wheel_radps = wheels.right_radps;
  s.odom_pose = {pose.position.x, pose.position.y,
                 internal::YawFromQuaternion(pose.orientation.x, pose.orientation.y,
                                             pose.orientation.z, pose.orientation.w)};
  s.command_age_ns = -1;  // the base does not say
  *status = s;
  return "";
}

void FollowCheck::OnCommand(const Twist2& commanded, int64_t mono_ns) {
  const bool asks = std::abs(commanded.linear_mps) >= kMinLinearMps ||
                    std::abs(commanded.angular_radps) >= kMinAngularRadps;
  commanded_ = commanded;
  if (!asks) {
    unfollowed_since_ns_ = -1;
  } else if (unfollowed_since_ns_ < 0) {
    unfollowed_since_ns_ = mono_ns;  // until the odometry shows it moving
  }
}

void FollowCheck::OnOdometry(const Twist2& measured, int64_t mono_ns) {
  if (unfollowed_since_ns_ < 0 || unfollowed_since_ns_ > mono_ns) return;
  auto follows = [](double commanded, double measured, double min) {
    return std::abs(commanded) >= min && measured * commanded > 0.0 &&
           std::abs(measured) >= kFollowFraction * std::abs(commanded);
  };
  if (follows(commanded_.linear_mps, measured.linear_mps, kMinLinearMps) ||
      follows(commanded_.angular_radps, measured.angular_radps, kMinAngularRadps)) {
    unfollowed_since_ns_ = -1;
  }
}

bool FollowCheck::NotFollowing(int64_t now_ns) const {
  return unfollowed_since_ns_ >= 0 &&
         static_cast<double>(now_ns - unfollowed_since_ns_) * 1e-9 >= kFollowWindowS;
}

std::vector<std::string> PoseBodies(const TeamConfig& config) {
  std::vector<std::string> bodies{config.payload_mocap_body};
  for (const RobotConfig& r : config.robots) bodies.push_back(r.mocap_body);
  return bodies;
}

PoseAssembler::PoseAssembler(std::vector<std::string> bodies)
    : bodies_(std::move(bodies)), latest_(bodies_.size()) {}

bool PoseAssembler::Add(size_t index, const msg::ros2::PoseStamped& pose, int64_t mono_ns,
                        std::string* problem) {
  if (index >= bodies_.size()) {
    ++rejected_;
    *problem =
        "pose for body index " + std::to_string(index) + " of " + std::to_string(bodies_.size());
    return false;
  }
  const std::string fault = msg::ros2::CheckPoseStamped(pose);
  if (!fault.empty()) {
    ++rejected_;
    *problem = "PoseStamped of mocap body '" + bodies_[index] + "': " + fault;
    return false;
  }
  latest_[index] = {true, pose, mono_ns};
  ++accepted_;
  return true;
}

MocapInput PoseAssembler::Snapshot(int64_t now_ns, double timeout_s) const {
  MocapInput in;
  int64_t newest = std::numeric_limits<int64_t>::min();
  const msg::ros2::PoseStamped* newest_pose = nullptr;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const Body& b = latest_[i];
    if (!b.heard) continue;
    const msg::ros2::Pose& p = b.pose.pose;
    msg::MocapRigidBody body;
    body.id = static_cast<int32_t>(i);
    body.name = bodies_[i];
    body.x_m = p.position.x, body.y_m = p.position.y, body.z_m = p.position.z;
    body.qx = p.orientation.x, body.qy = p.orientation.y;
    body.qz = p.orientation.z, body.qw = p.orientation.w;
    body.tracking_valid = static_cast<double>(now_ns - b.received_ns) * 1e-9 <= timeout_s;
    in.frame.bodies.push_back(body);
    if (b.received_ns > newest) {
      newest = b.received_ns;
      newest_pose = &b.pose;
    }
  }
  if (newest_pose == nullptr) return in;
  in.has_frame = true;
  in.received_ns = newest;
  in.frame.frame_number = accepted_;
  in.frame.capture_time_ns = msg::ros2::NsFromTime(newest_pose->header.stamp);
  return in;
}

}  // namespace haul::planner
