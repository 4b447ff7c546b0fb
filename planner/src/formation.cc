#include "haul/planner/formation.h"

#include "haul/common/checks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace haul::planner {
bool RobotSpec::IsValid(const std::string& name, std::string* error) const {
  if (!std::isfinite(offset_P.x_m) || !std::isfinite(offset_P.y_m)) {
    return FailWith(error, name + ": offset must be finite");
  }
  return CheckPositive(name + ".wheel_radius_m", wheel_radius_m, error) &&
         CheckPositive(name + ".wheel_separation_m", wheel_separation_m, error) &&
         CheckPositive(name + ".max_wheel_speed_radps", max_wheel_speed_radps, error);
}

WheelSpeeds WheelSpeedsFromTwist(const Twist2& twist, const RobotSpec& robot) {
  return TwistToWheels(twist, {robot.wheel_radius_m, robot.wheel_separation_m});
}

Twist2 TwistFromWheelSpeeds(const WheelSpeeds& wheels, const RobotSpec& robot) {
  return WheelsToTwist(wheels, {robot.wheel_radius_m, robot.wheel_separation_m});
}

double WheelSaturationFactor(const Twist2& twist, const RobotSpec& robot) {
  const WheelSpeeds w = WheelSpeedsFromTwist(twist, robot);
  const double fastest = std::max(std::abs(w.left_radps), std::abs(w.right_radps));
  return std::max(1.0, fastest / robot.max_wheel_speed_radps);
}

Twist2 SaturateTwist(const Twist2& twist, const RobotSpec& robot) {
  const double factor = WheelSaturationFactor(twist, robot);
  return {twist.linear_mps / factor, twist.angular_radps / factor};
}

void MapTranslation(const Vec2& velocity_W, const std::vector<double>& current_heading_W_rad,
                    std::vector<RobotMotion>* out) {
  const size_t count = current_heading_W_rad.size();
  out->resize(count);
  const double speed = Norm(velocity_W);
  if (speed <= 0.0) {
    for (size_t i = 0; i < count; ++i) (*out)[i] = {current_heading_W_rad[i], {0.0, 0.0}};
    return;
  }
  const double heading = std::atan2(velocity_W.y_m, velocity_W.x_m);
  for (size_t i = 0; i < count; ++i) (*out)[i] = {heading, {speed, 0.0}};
}

void MapRotation(double payload_yaw_W_rad, double yaw_rate_radps,
                 const std::vector<RobotSpec>& robots, std::vector<RobotMotion>* out) {
  out->resize(robots.size());
  const double c = std::cos(payload_yaw_W_rad);
  const double s = std::sin(payload_yaw_W_rad);
  const double turn = yaw_rate_radps >= 0.0 ? 0.5 * kPi : -0.5 * kPi;
  const double rate = std::abs(yaw_rate_radps);
  for (size_t i = 0; i < robots.size(); ++i) {
    const Vec2& o = robots[i].offset_P;
    // World-frame offset, then its bearing: the tangent is a quarter turn from it.
    const double wx = c * o.x_m - s * o.y_m;
    const double wy = s * o.x_m + c * o.y_m;
    const double arm = std::hypot(wx, wy);
    (*out)[i] = {WrapAngle(std::atan2(wy, wx) + turn), {arm * rate, yaw_rate_radps}};
  }
}

double TeamSaturationFactor(const std::vector<RobotMotion>& motions,
                            const std::vector<RobotSpec>& robots) {
  double factor = 1.0;
  for (size_t i = 0; i < motions.size(); ++i) {
    factor = std::max(factor, WheelSaturationFactor(motions[i].twist, robots[i]));
  }
  return factor;
}

double TeamMaxSpeed(const std::vector<RobotSpec>& robots) {
  double limit = std::numeric_limits<double>::infinity();
  for (const RobotSpec& r : robots)
    limit = std::min(limit, r.wheel_radius_m * r.max_wheel_speed_radps);
  return limit;
}

double TeamMaxYawRate(const std::vector<RobotSpec>& robots) {
  double limit = std::numeric_limits<double>::infinity();
  for (const RobotSpec& r : robots) {
    const double arm = Norm(r.offset_P) + 0.5 * r.wheel_separation_m;
    limit = std::min(limit, r.wheel_radius_m * r.max_wheel_speed_radps / arm);
  }
  return limit;
}

}  // namespace haul::planner
