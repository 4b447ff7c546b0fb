#pragma once
// Offline kinematic simulation of a team of differential-drive robots carrying a payload.
//
// Robots integrate their wheel speeds exactly (unicycle arcs) in fixed sub-steps, with an
// optional first-order motor lag and Gaussian wheel-speed noise. The payload follows the
// robots: its pose is the rigid fit (2-D Kabsch) of the formation offsets onto the robot
// positions. A one-off disturbance shifts payload and robots together at a given time.
// Nothing here waits on a clock; simulated time only advances inside Drive().

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "haul/common/se2.h"
#include "haul/planner/formation.h"

namespace haul::sim {

struct Disturbance {
  double time_s = 0.0;  // simulated time at which the push happens
  Vec2 shift_W;         // world-frame displacement of the payload (and the robots)
};

struct TeamSimOptions {
  double dt_s = 0.05;                    // integration sub-step
  double motor_time_constant_s = 0.0;    // first-order wheel lag; 0 = ideal motors
  double wheel_speed_noise_radps = 0.0;  // std. dev. of additive noise per wheel and sub-step
  // Fraction of the wheel's rim speed lost to slip on the ground: the robot moves as if its
  // wheels turned (1 - slip_fraction) times as fast. 0..1 (exclusive); 0 = no slip.
  double slip_fraction = 0.0;
  // Initial heading of each robot (one per robot); empty = every robot faces the payload yaw.
  std::vector<double> robot_start_yaw_rad;
  uint64_t seed = 1;
  std::optional<Disturbance> disturbance;
  // False on success; `error` names the bad field and its value.
  bool IsValid(std::string* error) const;
};

class TeamSim {
 public:
  // Robots start on the formation around `X_WP_start`, facing the payload heading.
  // Throws std::invalid_argument for invalid options or robots.
  TeamSim(std::vector<planner::RobotSpec> robots, const Pose2& X_WP_start,
          const TeamSimOptions& options);

  // Drives robot i at `commands[i]` (its commanded wheel speeds) for `duration_s`.
  void Drive(const std::vector<planner::WheelSpeeds>& commands, double duration_s);
  // Shifts the payload and every robot by `shift_W` at once (a push), now.
  void Push(const Vec2& shift_W);
  // Takes robot i out from under the payload (as an operator lifts a failed robot away): from
  // now on the payload is the rigid fit of the other robots' offsets, and robot i still moves on
  // its own wheels. With no robot left under it the payload stays where it is.
  void Remove(size_t robot);
  bool carries(size_t robot) const { return carried_.at(robot); }

  const Pose2& payload_W() const { return X_WP_; }
  const std::vector<Pose2>& robots_W() const { return X_WR_; }
  const std::vector<planner::RobotSpec>& robots() const { return robots_; }
  double time_s() const { return time_s_; }
  const TeamSimOptions& options() const { return options_; }
  bool disturbance_applied() const { return disturbance_applied_; }
  // Wheel speeds as the wheels turn (after the motor lag, before noise and slip), per robot.
  const std::vector<planner::WheelSpeeds>& wheel_speeds() const { return actual_; }

 private:
  void Step(const std::vector<planner::WheelSpeeds>& commands, double dt_s);
  void FitPayload();
  void ApplyDisturbanceIfDue();

  std::vector<planner::RobotSpec> robots_;
  TeamSimOptions options_;
  std::vector<Pose2> X_WR_;
  std::vector<planner::WheelSpeeds> actual_;  // wheel speeds after lag
  std::vector<bool> carried_;                 // robot i is under the payload
  Pose2 X_WP_;
  double time_s_ = 0.0;
  bool disturbance_applied_ = false;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

// The rigid fit: the payload pose that best maps `offsets_P` onto `positions_W` in the least
// squares sense. With fewer than two distinct offsets the heading is `fallback_yaw_rad`.
Pose2 FitRigid(const std::vector<planner::RobotSpec>& robots, const std::vector<Pose2>& X_WR,
               double fallback_yaw_rad);

}  // namespace haul::sim
