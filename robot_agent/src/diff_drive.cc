#include "haul/robot_agent/diff_drive.h"

#include <algorithm>
#include <cmath>

namespace haul::agent {

WheelSpeeds SaturateKeepingCurvature(const WheelSpeeds& w, double max_radps) {
  const double largest = std::max(std::abs(w.left_radps), std::abs(w.right_radps));
  if (largest <= max_radps) return w;
  const double scale = max_radps / largest;
  return {w.left_radps * scale, w.right_radps * scale};
}

WheelSpeeds LimitAcceleration(const WheelSpeeds& current, const WheelSpeeds& target,
                              double max_accel_radps2, double dt_s) {
  const double dl = target.left_radps - current.left_radps;
  const double dr = target.right_radps - current.right_radps;
  const double largest = std::max(std::abs(dl), std::abs(dr));
  const double allowed = max_accel_radps2 * dt_s;
  if (largest <= allowed) return target;
  const double fraction = allowed / largest;
  return {current.left_radps + dl * fraction, current.right_radps + dr * fraction};
}

void WheelOdometry::Update(double left_rad, double right_rad) {
  if (!initialised_) {
    initialised_ = true;
    left_rad_ = left_rad;
    right_rad_ = right_rad;
    return;
  }
  const double dl = (left_rad - left_rad_) * geometry_.wheel_radius_m;
  const double dr = (right_rad - right_rad_) * geometry_.wheel_radius_m;
  left_rad_ = left_rad;
  right_rad_ = right_rad;
  const double ds = 0.5 * (dl + dr);
  const double dyaw = (dr - dl) / geometry_.wheel_separation_m;
  const double mid = pose_.yaw_rad + 0.5 * dyaw;
  pose_.x_m += ds * std::cos(mid);
  pose_.y_m += ds * std::sin(mid);
  pose_.yaw_rad = WrapAngle(pose_.yaw_rad + dyaw);
}

}  // namespace haul::agent
