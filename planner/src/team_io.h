#pragma once
// haul-planner's DDS side of the team, chosen per robot by the team file: where each robot's
// commands go (haul-agent: RobotCommand on haul/robot/<id>/command; interface ros2: Twist on
// rt/<ns>/cmd_vel) and where its status comes from (RobotStatus on haul/robot/<id>/status, or
// Odometry on rt/<ns>/odom),
// and where the poses come from (mocap.input bridge: MocapFrame; ros2: PoseStamped on
// rt/<mocap ns>/<body>/pose). OnlineController sees only OnlineInputs and RobotCommands, so it
// stays DDS-free and treats every robot the same way. Internal to haul-planner.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "haul/common/clock.h"
#include "haul/common/dds.h"
#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "haul/idl/ros2_messages.h"
#include "haul/planner/online.h"
#include "haul/planner/ros2_adapters.h"

namespace haul::planner {

// The latest inputs, written by DDS callbacks (any thread) and copied by the loop once per
// tick. Bad messages are counted, never used: a robot or body whose messages are all bad ages
// like a silent one.
class InputStore {
 public:
  InputStore(const TeamConfig& config, const Clock& mono);

  void OnMocap(const msg::MocapFrame& frame);
  // RobotStatus of a haul robot; a status for a ROS 2 robot's id is ignored (counted).
  void OnStatus(const msg::RobotStatus& status);
  void OnOdometry(const RobotConfig& robot, const msg::ros2::Odometry& odometry);
  // PoseStamped of the body with this index in PoseBodies(config).
  void OnPose(size_t body, const msg::ros2::PoseStamped& pose);
  // Whether something subscribes a ROS 2 robot's cmd_vel (TeamLinks sets it). Until then the
  // robot's status is kStarting, so the mission cannot start while a robot cannot hear the
  // planner (Fast DDS and another vendor can take seconds to discover each other).
  void SetCommandHeard(std::function<bool(uint32_t robot_id)> heard);
  // A command sent to a ROS 2 robot, for its FollowCheck: a base that does not move as told
  // for FollowCheck::kFollowWindowS gets state kFault.
  void OnCommandSent(const msg::RobotCommand& command);

  OnlineInputs Snapshot() const;
  // Returns at the first mocap frame (for mocap.input ros2: the first pose of any body) that
  // arrives after `earliest`, or at `latest` when none comes. A frame that was already waiting
  // at `earliest` does not count: the caller runs on a frame that has just come in. `mono` (the
  // constructor's) must be the steady clock, the clock of `earliest`.
  void WaitForFrame(std::chrono::steady_clock::time_point earliest,
                    std::chrono::steady_clock::time_point latest) const;

  struct Counts {
    uint64_t bad_statuses = 0;
    uint64_t foreign_statuses = 0;  // RobotStatus for a robot with interface ros2
    uint64_t bad_odometry = 0;
    uint64_t bad_poses = 0;
    std::string last_problem;  // what was wrong with the last rejected ROS 2 message
  };
  Counts counts() const;

 private:
  const TeamConfig& config_;
  const Clock& mono_;
  WallClock wall_;  // latency tracing only
  mutable std::mutex mutex_;
  mutable std::condition_variable frame_arrived_;
  int64_t last_frame_ns_ = -1;  // monotonic arrival of the newest frame or pose
  OnlineInputs inputs_;
  PoseAssembler poses_;
  std::map<uint32_t, FollowCheck> follow_;  // per ROS 2 robot
  Counts counts_;
  std::function<bool(uint32_t)> command_heard_;  // set once, before the loop starts
};

// Every DDS endpoint of the planner for the team. Made before the loop starts; Send is called
// from the loop's thread only.
class TeamLinks {
 public:
  // Throws dds::DdsError naming the topic or profile that could not be created.
  TeamLinks(dds::Participant& participant, const TeamConfig& config, InputStore* store);
  ~TeamLinks();
  TeamLinks(const TeamLinks&) = delete;
  TeamLinks& operator=(const TeamLinks&) = delete;

  // Each command to its robot: RobotCommand for a haul robot, TwistForCommand for a ROS 2 one.
  void Send(const std::vector<msg::RobotCommand>& commands);
  // Lines for the start banner: each kind of endpoint, its topics and the QoS in force.
  std::vector<std::string> Describe() const;
  // RobotStatus samples dropped because their robot_id is not their topic's robot.
  uint64_t MisaddressedStatuses() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace haul::planner
