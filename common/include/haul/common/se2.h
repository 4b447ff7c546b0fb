#pragma once
// Planar rigid-body maths (SE(2)) used by every haul module.
//
// Conventions: right-handed world frame W with z up; yaw is measured counter-clockwise from +x.
// A Pose2 X_AB is the pose of frame B expressed in frame A. All angles are radians, all lengths
// metres. No function here allocates or throws.

#include <cmath>

namespace haul {

inline constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to [-pi, pi).
double WrapAngle(double angle_rad);

struct Vec2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// Unicycle body twist: forward speed along the body x axis and yaw rate.
struct Twist2 {
  double linear_mps = 0.0;
  double angular_radps = 0.0;
};

// X_AC = X_AB * X_BC. The result's yaw is wrapped.
Pose2 Compose(const Pose2& X_AB, const Pose2& X_BC);
// X_BA from X_AB.
Pose2 Inverse(const Pose2& X_AB);
// X_BC = X_AB^-1 * X_AC: the pose of C seen from B, both given in A.
Pose2 Between(const Pose2& X_AB, const Pose2& X_AC);
// p_A = X_AB * p_B.
Vec2 TransformPoint(const Pose2& X_AB, const Vec2& p_B);
// Rotates a vector by yaw (no translation).
Vec2 Rotate(double yaw_rad, const Vec2& v);

double Norm(const Vec2& v);
double Distance(const Vec2& a, const Vec2& b);
inline Vec2 Position(const Pose2& X) { return {X.x_m, X.y_m}; }
// True when every component is finite.
bool IsFinite(const Pose2& X);
bool IsFinite(const Twist2& V);

}  // namespace haul
