#include "haul/common/diff_drive.h"

namespace haul {

WheelSpeeds TwistToWheels(const Twist2& t, const DiffDriveGeometry& g) {
  const double half_track = 0.5 * g.wheel_separation_m * t.angular_radps;
  return {(t.linear_mps - half_track) / g.wheel_radius_m,
          (t.linear_mps + half_track) / g.wheel_radius_m};
}

Twist2 WheelsToTwist(const WheelSpeeds& w, const DiffDriveGeometry& g) {
  return {0.5 * g.wheel_radius_m * (w.left_radps + w.right_radps),
          g.wheel_radius_m * (w.right_radps - w.left_radps) / g.wheel_separation_m};
}

}  // namespace haul
