#pragma once
// Ceres cost functions of the centroid problem, with analytic Jacobians (internal header).
//
// Parameter blocks: a pose is double[3] = (x_m, y_m, yaw_rad) in W; a control is double[3] =
// (vx_mps, vy_mps, yaw_rate_radps) in W. Translational residuals are rotated into a fixed
// "residual frame" (the reference heading of the step), which makes every cost invariant to a
// rotation of the whole scenario even when the x and y sigmas differ.

#include <ceres/sized_cost_function.h>

#include <array>

#include "haul/common/se2.h"
#include "haul/planner/problem.h"

namespace haul::planner::internal {

// The residual frame: a heading and its cosine and sine.
struct Frame {
  double yaw_rad = 0.0;
  double cos = 1.0;
  double sin = 0.0;
};
void SetFrame(double yaw_rad, Frame* frame);

// r = S * [R(frame)^T (p - p_target); wrap(yaw - yaw_target)]. Used for the state and terminal
// priors (the target's heading is the residual frame).
class PosePriorCost final : public ceres::SizedCostFunction<3, 3> {
 public:
  PosePriorCost() = default;
  void Set(const Pose2& target_W, const std::array<double, 3>& sigmas);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Pose2 target_W_;
  Frame frame_;
  std::array<double, 3> inv_sigma_ = {1.0, 1.0, 1.0};
};

// The speed factor: a prior toward the reference control plus hinges that enforce the speed
// limits. r[0..1] = R^T (v - v_ref) / s_xy, r[2] = (w - w_ref) / s_w,
// r[3] = max(0, |v| - v_max) / s_limit, r[4] = max(0, |w| - w_max) / s_limit.
class SpeedCost final : public ceres::SizedCostFunction<5, 3> {
 public:
  struct Limits {
    double max_speed_mps = 0.25;
    double max_yaw_rate_radps = 0.5;
    double sigma = 1e-3;
  };
  SpeedCost() = default;
  void Set(const std::array<double, 3>& reference, double frame_yaw_rad,
           const std::array<double, 3>& sigmas, const Limits& limits);
  // Multiplies the hinges (and so their Jacobians) by `factor`: the penalty rounds stiffen them
  // with the obstacle terms, so a stiffened obstacle cannot buy a speed beyond the limit.
  void StiffenLimits(double factor) { limits_.sigma /= factor; }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::array<double, 3> reference_ = {0.0, 0.0, 0.0};
  Frame frame_;
  std::array<double, 3> inv_sigma_ = {1.0, 1.0, 1.0};
  Limits limits_;
};

// Motion model between C_n, U_n and C_{n+1}:
// r = S * [R^T (p1 - p0 - dt v); wrap(yaw1 - yaw0 - dt w)].
class MotionCost final : public ceres::SizedCostFunction<3, 3, 3, 3> {
 public:
  MotionCost() = default;
  void Set(double dt_s, double frame_yaw_rad, const std::array<double, 3>& sigmas);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double dt_s_ = 1.0;
  Frame frame_;
  std::array<double, 3> inv_sigma_ = {1.0, 1.0, 1.0};
};

// Obstacle factor on the segment from C_n to C_{n+1}: r = max(0, 1 - d / R) / sigma, where d is
// the distance from the obstacle centre to the segment, so the clearance is checked at both
// waypoints and everywhere between them. At d = 0 the gradient direction is the segment's
// normal (or zero for a degenerate segment): no division by zero.
class ObstacleSegmentCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  ObstacleSegmentCost() = default;
  void Set(const Vec2& center_W, double safety_radius_m, double sigma);
  // Multiplies the residual (and so its Jacobian) by `factor` (penalty rounds).
  void Stiffen(double factor) { inv_sigma_ *= factor; }
  // Distance by which the segment [a, b] cuts into the safety radius (<= 0 when clear).
  double Intrusion(const double* a, const double* b) const;
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Vec2 center_W_;
  double radius_m_ = 1.0;
  double inv_sigma_ = 1.0;
};

// Obstacle factor on one robot's disc during the step from C_n = a to C_{n+1} = b, played as
// the executor plays it: first a turn in place at a, then a drive to b at b's heading. A sample
// is either a point of the turn (the centroid at a, the heading a.yaw + beta wrap(b.yaw - a.yaw))
// or the whole drive (the robot's segment from a to b at b's heading; its point nearest the
// obstacle counts). With q the robot's centre there and d its distance to the obstacle's,
// r = max(0, 1 - d / R) / sigma, R being the obstacle's radius plus the robot's plus the margin.
class RobotObstacleCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  struct Sample {
    double beta = 1.0;   // how far through the step's turn (a turn sample)
    bool drive = false;  // true: the drive, as a segment (beta is then 1)
  };
  RobotObstacleCost() = default;
  void Set(const Vec2& center_W, double safety_radius_m, double sigma, const Vec2& offset_P,
           const Sample& sample);
  void Stiffen(double factor) { inv_sigma_ *= factor; }
  double Intrusion(const double* a, const double* b) const;
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  // The robot's centre for a and b, how far along the step's drive it is (0: at a, 1: at b),
  // and dq/dyaw at that heading.
  Vec2 RobotCenter(const double* a, const double* b, double* along, Vec2* d_yaw) const;
  Vec2 center_W_;
  double radius_m_ = 1.0;
  double inv_sigma_ = 1.0;
  Vec2 offset_P_;
  Sample sample_;
};

}  // namespace haul::planner::internal
