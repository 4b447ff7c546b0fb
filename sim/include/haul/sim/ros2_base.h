#pragma once
// A TurtleBot-like ROS 2 base driver for the simulated team, free of DDS: what haul-ros2-base
// runs for a robot with interface ros2, in place of the base driver (turtlebot3_node and its
// kind) such a robot runs itself. geometry_msgs/Twist comes in; the robot's two motor
// controllers on its CAN bus (haul-sim's virtual ODrives) are driven as the robot's own firmware
// would; nav_msgs/Odometry goes out.
//
//   haul::sim::Ros2Base base(robot, bus, wall_clock);
//   base.Start(now);                       // controllers to closed-loop velocity control
//   base.OnTwist(twist, now);              // each cmd_vel sample
//   base.OnFrame(frame, now);              // each CAN frame (any thread)
//   base.Step(now);                        // once per control period
//   odom_writer.Write(base.Odometry(now)); // once ready()
//
// Like a real base:
// - a twist is clamped to max_linear_mps / max_angular_radps (as base firmware constrains its
//   goal velocity); a non-finite twist is dropped (counted, logged);
// - a twist drives the wheels until the next one, for at most cmd_timeout_s: then the wheels
//   ramp to zero within agent.stop_ramp_s (its own cmd_vel timeout; the planner is not needed
//   to stop it);
// - the wheels are limited to max_wheel_speed_radps and agent.max_wheel_accel_radps2.
// The motor-controller side (enable, limits, the stale-command ramp, heartbeat faults) is
// haul::agent::Agent's, so the simulated controllers see exactly the frames they see from
// haul-agent: the plant needs nothing new. Methods are thread-safe; nothing throws after
// construction.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/idl/ros2_messages.h"

namespace haul::sim {

struct Ros2BaseCounters {
  uint64_t twists = 0;    // cmd_vel samples used
  uint64_t clamped = 0;   // of which clamped to the robot's limits
  uint64_t rejected = 0;  // non-finite, dropped
};

class Ros2Base {
 public:
  // `robot` must have passed haul::Validate; `bus` and `wall` must outlive the base.
  Ros2Base(const RobotConfig& robot, can::CanBus& bus, const Clock& wall);
  ~Ros2Base();
  Ros2Base(const Ros2Base&) = delete;
  Ros2Base& operator=(const Ros2Base&) = delete;

  // CAN receive filters: every frame of the robot's two controllers.
  static std::vector<can::CanFilter> ReceiveFilters(const RobotConfig& robot);

  void Start(int64_t now_ns);
  void OnTwist(const msg::ros2::Twist& twist, int64_t now_ns);
  void OnFrame(const can::CanFrame& frame, int64_t now_ns);
  void Step(int64_t now_ns);
  void Stop(int64_t now_ns);  // wheels to zero, controllers idle

  bool ready() const;               // both controllers in closed-loop control
  std::string start_error() const;  // why they did not get there (empty while not failed)

  // Wheel odometry: pose of base_footprint in odom (integrated from the encoders), twist in
  // base_footprint from the measured wheel speeds, stamped with the wall clock.
  msg::ros2::Odometry Odometry(int64_t now_ns) const;

  Ros2BaseCounters counters() const;
  std::vector<std::string> TakeLog();  // messages since the last call

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace haul::sim
