#pragma once
// Per-robot mapping of a centroid control (the paper's Eq. 4-5) and wheel-speed saturation.
//
// A team of I robots holds the payload P at fixed offsets p_PRi (payload frame). One centroid
// control U = (v_W, w) over a step is executed as the paper does: first the payload rotation
// (each robot pivots to its tangent heading and drives its arc, v_i = l_i |w|, w_i = w), then
// the translation (each robot pivots to the travel direction and drives at |v_W|). The mapping
// is allocation-free: callers pass output spans sized to the team.

#include <string>
#include <vector>

#include "haul/common/diff_drive.h"
#include "haul/common/se2.h"

namespace haul::planner {

struct RobotSpec {
  Vec2 offset_P;                  // robot position in the payload frame (m)
  double wheel_radius_m = 0.033;  // TurtleBot3 Waffle Pi
  double wheel_separation_m = 0.287;
  double max_wheel_speed_radps = 7.8;  // 0.26 m/s at the wheel radius
  // False on success; `error` names the field, prefixed by `name` (e.g. "formation[2]").
  bool IsValid(const std::string& name, std::string* error) const;
};

using haul::WheelSpeeds;  // haul/common/diff_drive.h

// One robot's part of a phase: the heading to pivot to first, then the twist to drive.
struct RobotMotion {
  double heading_W_rad = 0.0;
  Twist2 twist;
};

// Differential-drive inverse kinematics: left = (v - w L/2) / r, right = (v + w L/2) / r.
WheelSpeeds WheelSpeedsFromTwist(const Twist2& twist, const RobotSpec& robot);
// Forward kinematics, the inverse of WheelSpeedsFromTwist.
Twist2 TwistFromWheelSpeeds(const WheelSpeeds& wheels, const RobotSpec& robot);
// The factor (>= 1) by which `twist` must be slowed so that no wheel exceeds its limit.
double WheelSaturationFactor(const Twist2& twist, const RobotSpec& robot);
// Scales v and w by the same factor so that no wheel exceeds its limit (ratio v/w kept).
Twist2 SaturateTwist(const Twist2& twist, const RobotSpec& robot);

// Translation phase: every robot faces the travel direction and drives at the centroid speed.
// A zero velocity keeps each robot's current heading, given in `current_heading_W_rad`.
void MapTranslation(const Vec2& velocity_W, const std::vector<double>& current_heading_W_rad,
                    std::vector<RobotMotion>* out);
// Rotation phase about the centroid at yaw rate w: robot i at bearing b_i (world) pivots to
// b_i + sign(w) pi/2 and drives v_i = l_i |w| with yaw rate w.
void MapRotation(double payload_yaw_W_rad, double yaw_rate_radps,
                 const std::vector<RobotSpec>& robots, std::vector<RobotMotion>* out);

// Largest speed-up-free scale for a whole team: max over robots of WheelSaturationFactor.
// Dividing every robot's twist by it (and stretching the phase by it) keeps the formation rigid.
double TeamSaturationFactor(const std::vector<RobotMotion>& motions,
                            const std::vector<RobotSpec>& robots);

// The speed limits a team can drive at: translation |v| <= min r_i u_max and, in the rotation
// phase, |w| <= min r_i u_max / (l_i + L_i / 2).
double TeamMaxSpeed(const std::vector<RobotSpec>& robots);
double TeamMaxYawRate(const std::vector<RobotSpec>& robots);

}  // namespace haul::planner
