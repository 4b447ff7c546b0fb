#include "haul/common/se2.h"

namespace haul {

double WrapAngle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  // fmod can return exactly 2*pi after the shift for tiny negative inputs.
  if (a >= 2.0 * kPi) a -= 2.0 * kPi;
  return a - kPi;
}

Vec2 Rotate(double yaw_rad, const Vec2& v) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  return {c * v.x_m - s * v.y_m, s * v.x_m + c * v.y_m};
}

Vec2 TransformPoint(const Pose2& X_AB, const Vec2& p_B) {
  const Vec2 r = Rotate(X_AB.yaw_rad, p_B);
  return {X_AB.x_m + r.x_m, X_AB.y_m + r.y_m};
}

Pose2 Compose(const Pose2& X_AB, const Pose2& X_BC) {
  const Vec2 p = TransformPoint(X_AB, {X_BC.x_m, X_BC.y_m});
  return {p.x_m, p.y_m, WrapAngle(X_AB.yaw_rad + X_BC.yaw_rad)};
}

Pose2 Inverse(const Pose2& X_AB) {
  const Vec2 p = Rotate(-X_AB.yaw_rad, {-X_AB.x_m, -X_AB.y_m});
  return {p.x_m, p.y_m, WrapAngle(-X_AB.yaw_rad)};
}

Pose2 Between(const Pose2& X_AB, const Pose2& X_AC) { return Compose(Inverse(X_AB), X_AC); }

double Norm(const Vec2& v) { return std::hypot(v.x_m, v.y_m); }

double Distance(const Vec2& a, const Vec2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

bool IsFinite(const Pose2& X) {
  return std::isfinite(X.x_m) && std::isfinite(X.y_m) && std::isfinite(X.yaw_rad);
}

bool IsFinite(const Twist2& V) {
  return std::isfinite(V.linear_mps) && std::isfinite(V.angular_radps);
}

}  // namespace haul
