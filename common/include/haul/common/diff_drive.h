#pragma once
// Differential-drive kinematics shared by the planner (per-robot mapping), the agent (wheel
// commands) and the simulators. Wheel speeds are at the wheel, in rad/s, forward positive;
// twists are in the robot's body frame (x forward, z up).

#include "haul/common/se2.h"

namespace haul {

struct DiffDriveGeometry {
  double wheel_radius_m = 0.033;      // TurtleBot3 Waffle Pi
  double wheel_separation_m = 0.287;  // between the wheel contact points
};

struct WheelSpeeds {
  double left_radps = 0.0;
  double right_radps = 0.0;
};

// Inverse kinematics: left = (v - w L/2) / r, right = (v + w L/2) / r.
WheelSpeeds TwistToWheels(const Twist2& twist, const DiffDriveGeometry& geometry);
// Forward kinematics, the inverse of TwistToWheels.
Twist2 WheelsToTwist(const WheelSpeeds& wheels, const DiffDriveGeometry& geometry);

}  // namespace haul
