#pragma once
// Differential-drive kinematics and wheel-speed limits. Wheel speeds are at the wheel, in rad/s,
// forward positive; twists are in the robot's body frame (x forward, z up).

#include "haul/common/se2.h"

namespace haul::agent {

struct DiffDriveGeometry {
  double wheel_radius_m = 0.033;
  double wheel_separation_m = 0.287;
};

struct WheelSpeeds {
  double left_radps = 0.0;
  double right_radps = 0.0;
};

WheelSpeeds TwistToWheels(const Twist2& twist, const DiffDriveGeometry& geometry);
Twist2 WheelsToTwist(const WheelSpeeds& wheels, const DiffDriveGeometry& geometry);

// Scales both wheels by one factor so neither exceeds `max_radps`: the path's curvature
// (angular / linear) is kept and the robot slows down along the same arc.
WheelSpeeds SaturateKeepingCurvature(const WheelSpeeds& wheels, double max_radps);

// One step from `current` towards `target` with no wheel changing faster than
// `max_accel_radps2`; both wheels move by the same fraction of their difference, so the
// commanded curvature is reached without detours through other arcs.
WheelSpeeds LimitAcceleration(const WheelSpeeds& current, const WheelSpeeds& target,
                              double max_accel_radps2, double dt_s);

// Dead-reckoned pose from wheel angles (rad, forward positive), midpoint integration.
class WheelOdometry {
 public:
  explicit WheelOdometry(const DiffDriveGeometry& geometry) : geometry_(geometry) {}
  void Update(double left_rad, double right_rad);
  const Pose2& pose() const { return pose_; }

 private:
  DiffDriveGeometry geometry_;
  bool initialised_ = false;
  double left_rad_ = 0.0;
  double right_rad_ = 0.0;
  Pose2 pose_;
};

}  // namespace haul::agent
