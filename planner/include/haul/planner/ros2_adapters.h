#pragma once
// What haul-planner says to and hears from ROS 2 nodes, free of DDS: a robot that runs its own
// ROS 2 base driver (interface: ros2 in the team file) and a ROS 2 mocap driver (mocap.input:
// ros2). OnlineController knows nothing of ROS 2; these turn its RobotCommand into the Twist the
// base gets, and the base's Odometry and the driver's poses into the RobotStatus and MocapFrame
// it reads, so its safety behaviour is the same for every robot:
//   - a robot's STOP is a zero Twist, streamed every tick like every command (during a hold,
//     and for goal_hold_s after the goal or a fault), then silence: the base's own cmd_vel
//     timeout stops it if the planner dies;
//   - a ROS 2 robot's liveness is the age of its Odometry (robot_status_timeout_s), as a haul
//     robot's is the age of its RobotStatus; a base driver reports no faults on odom;
//   - a ROS 2 robot is ready to start when its Odometry is fresh and something subscribes its
//     cmd_vel (haul-planner marks it kStarting until then);
//   - a base reports no faults, so one that stops driving (a motor fault, an e-stop, a wheel
//     blocked) shows only as a robot that does not move when told to: FollowCheck turns that
//     into a fault (kFault) after kFollowWindowS, and the team is stopped as for a faulty agent.
//
//   haul::planner::PoseAssembler poses({"payload", "robot1", "robot2"});
//   poses.Add(1, pose_stamped, mono_ns, &why);           // from each body's topic
//   const MocapInput mocap = poses.Snapshot(now_mono_ns, config.planner.mocap_timeout_s);

#include <cstdint>
#include <string>
#include <vector>

#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "haul/idl/ros2_messages.h"
#include "haul/planner/online.h"

namespace haul::planner {

// The Twist for a command: linear.x = twist.linear_mps, angular.z = twist.angular_radps for
// DRIVE and PIVOT, all zero for STOP. The planner's commands are already within the robot's
// limits (and checked as an agent would check them).
msg::ros2::Twist TwistForCommand(const msg::RobotCommand& command);

// The RobotStatus that stands for a ROS 2 robot's Odometry: state kActive, no fault bits,
// wheel speeds from the odometry twist by the robot's wheel radius and separation, odom_pose
// from the pose (yaw from the quaternion), created_at from the header stamp. Empty on success;
// else what is wrong with the message (CheckOdometry), and *status is left alone.
std::string StatusFromOdometry(const RobotConfig& robot, const msg::ros2::Odometry& odometry,
                               msg::RobotStatus* status);

// Whether a ROS 2 base does what its cmd_vel says, judged from its Odometry twist. A command
// counts when it asks for at least kMinLinearMps or kMinAngularRadps; the base follows it when
// its measured speed on such an axis is at least kFollowFraction of the commanded one, with the
// same sign. A base that has not followed the commands it got for kFollowWindowS is not
// following. Not thread-safe.
class FollowCheck {
 public:
  static constexpr double kMinLinearMps = 0.03;
  static constexpr double kMinAngularRadps = 0.15;
  static constexpr double kFollowFraction = 0.2;
  static constexpr double kFollowWindowS = 2.0;

  void OnCommand(const Twist2& commanded, int64_t mono_ns);
  void OnOdometry(const Twist2& measured, int64_t mono_ns);
  // True once the base has ignored its commands for kFollowWindowS; false again when it follows.
  bool NotFollowing(int64_t now_ns) const;

 private:
  Twist2 commanded_;
  int64_t unfollowed_since_ns_ = -1;  // -1: following, or nothing asked of it
};

// The bodies of mocap.input ros2, in topic order: the payload, then each robot (team order).
std::vector<std::string> PoseBodies(const TeamConfig& config);

// The payload's and robots' poses, one PoseStamped topic per body, as the MocapFrame that
// haul-mocap-bridge would have sent. Poses are taken as they come (x, y in the mocap world
// frame W, z up, yaw from the quaternion), with the monotonic time they arrived. Not
// thread-safe: the caller serialises Add and Snapshot.
class PoseAssembler {
 public:
  // Body names (mocap_body of the payload and of each robot); their index is their topic's.
  explicit PoseAssembler(std::vector<std::string> bodies);

  // A pose of bodies[index] arrived at `mono_ns`. False, with *problem naming the body and the
  // fault, when the message is unusable (CheckPoseStamped) or index is out of range: the body
  // keeps its last good pose, which ages.
  bool Add(size_t index, const msg::ros2::PoseStamped& pose, int64_t mono_ns, std::string* problem);

  // The controller's mocap input at `now_ns`: every body heard of, tracked when its last good
  // pose is at most `timeout_s` old (so one silent body holds the team as an untracked body
  // does); received_ns is the newest arrival, so the frame ages only when every topic is
  // silent; frame_number counts the poses accepted; capture time from the newest pose's header
  // stamp. has_frame stays false until the first good pose.
  MocapInput Snapshot(int64_t now_ns, double timeout_s) const;

  const std::vector<std::string>& bodies() const { return bodies_; }
  uint64_t accepted() const { return accepted_; }
  uint64_t rejected() const { return rejected_; }

 private:
  struct Body {
    bool heard = false;
    msg::ros2::PoseStamped pose;
    int64_t received_ns = 0;
  };
  std::vector<std::string> bodies_;
  std::vector<Body> latest_;
  uint64_t accepted_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace haul::planner
