#pragma once
// Differential-drive kinematics and wheel-speed limits. Wheel speeds are at the wheel, in rad/s,
// forward positive; twists are in the robot's body frame (x forward, z up).

#include "haul/common/diff_drive.h"
#include "haul/common/se2.h"

namespace haul::agent {

// The kinematics themselves live in haul/common/diff_drive.h, shared with the planner.
using haul::DiffDriveGeometry;
using haul::TwistToWheels;
using haul::WheelSpeeds;
using haul::WheelsToTwist;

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
