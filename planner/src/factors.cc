#include "factors.h"

#include <algorithm>
#include <cmath>

namespace haul::planner::internal {
namespace {

std::array<double, 3> Inverse(const std::array<double, 3>& sigmas) {
  return {1.0 / sigmas[0], 1.0 / sigmas[1], 1.0 / sigmas[2]};
}

// Writes S * [R^T 0; 0 1] * sign into a row-major 3x3 Jacobian.
void WriteRotatedIdentity(double c, double s, const std::array<double, 3>& inv_sigma, double sign,
                          double* J) {
  J[0] = sign * inv_sigma[0] * c;
  J[1] = sign * inv_sigma[0] * s;
  J[2] = 0.0;
  J[3] = -sign * inv_sigma[1] * s;
  J[4] = sign * inv_sigma[1] * c;
  J[5] = 0.0;
  J[6] = 0.0;
  J[7] = 0.0;
  J[8] = sign * inv_sigma[2];
}

}  // namespace

// Re-targeting happens every solve; the trigonometry only when the heading really changed.
void SetFrame(double yaw_rad, Frame* frame) {
  if (frame->yaw_rad == yaw_rad) return;
  frame->yaw_rad = yaw_rad;
  frame->cos = std::cos(yaw_rad);
  frame->sin = std::sin(yaw_rad);
}

void PosePriorCost::Set(const Pose2& target_W, const std::array<double, 3>& sigmas) {
  SetFrame(target_W.yaw_rad, &frame_);
  target_W_ = target_W;
  inv_sigma_ = Inverse(sigmas);
}

bool PosePriorCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const double* C = parameters[0];
  const double dx = C[0] - target_W_.x_m;
  const double dy = C[1] - target_W_.y_m;
  residuals[0] = inv_sigma_[0] * (frame_.cos * dx + frame_.sin * dy);
  residuals[1] = inv_sigma_[1] * (-frame_.sin * dx + frame_.cos * dy);
  residuals[2] = inv_sigma_[2] * WrapAngle(C[2] - target_W_.yaw_rad);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    WriteRotatedIdentity(frame_.cos, frame_.sin, inv_sigma_, 1.0, jacobians[0]);
  }
  return true;
}

void SpeedCost::Set(const std::array<double, 3>& reference, double frame_yaw_rad,
                    const std::array<double, 3>& sigmas, const Limits& limits) {
  reference_ = reference;
  SetFrame(frame_yaw_rad, &frame_);
  inv_sigma_ = Inverse(sigmas);
  limits_ = limits;
}

bool SpeedCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const double* U = parameters[0];
  const double dx = U[0] - reference_[0];
  const double dy = U[1] - reference_[1];
  residuals[0] = inv_sigma_[0] * (frame_.cos * dx + frame_.sin * dy);
  residuals[1] = inv_sigma_[1] * (-frame_.sin * dx + frame_.cos * dy);
  residuals[2] = inv_sigma_[2] * (U[2] - reference_[2]);
  const double inv_limit = 1.0 / limits_.sigma;
  const double speed = std::hypot(U[0], U[1]);
  const double speed_excess = speed - limits_.max_speed_mps;
  const double rate_excess = std::abs(U[2]) - limits_.max_yaw_rate_radps;
  residuals[3] = speed_excess > 0.0 ? inv_limit * speed_excess : 0.0;
  residuals[4] = rate_excess > 0.0 ? inv_limit * rate_excess : 0.0;
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  double* J = jacobians[0];
  std::fill(J, J + 15, 0.0);
  WriteRotatedIdentity(frame_.cos, frame_.sin, inv_sigma_, 1.0, J);
  // speed > max_speed_mps > 0 inside the hinge, so the division is safe.
  if (speed_excess > 0.0) {
    J[9] = inv_limit * U[0] / speed;
    J[10] = inv_limit * U[1] / speed;
  }
  if (rate_excess > 0.0) J[14] = inv_limit * (U[2] > 0.0 ? 1.0 : -1.0);
  return true;
}

void MotionCost::Set(double dt_s, double frame_yaw_rad, const std::array<double, 3>& sigmas) {
  dt_s_ = dt_s;
  SetFrame(frame_yaw_rad, &frame_);
  inv_sigma_ = Inverse(sigmas);
}

bool MotionCost::Evaluate(double const* const* parameters, double* residuals,
                          double** jacobians) const {
  const double* C0 = parameters[0];
  const double* U = parameters[1];
  const double* C1 = parameters[2];
  const double ex = C1[0] - C0[0] - dt_s_ * U[0];
  const double ey = C1[1] - C0[1] - dt_s_ * U[1];
  residuals[0] = inv_sigma_[0] * (frame_.cos * ex + frame_.sin * ey);
  residuals[1] = inv_sigma_[1] * (-frame_.sin * ex + frame_.cos * ey);
  residuals[2] = inv_sigma_[2] * WrapAngle(C1[2] - C0[2] - dt_s_ * U[2]);
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr)
    WriteRotatedIdentity(frame_.cos, frame_.sin, inv_sigma_, -1.0, jacobians[0]);
  if (jacobians[1] != nullptr) {
    WriteRotatedIdentity(frame_.cos, frame_.sin, inv_sigma_, -dt_s_, jacobians[1]);
  }
  if (jacobians[2] != nullptr)
    WriteRotatedIdentity(frame_.cos, frame_.sin, inv_sigma_, 1.0, jacobians[2]);
  return true;
}

void ObstacleSegmentCost::Set(const Vec2& center_W, double safety_radius_m, double sigma) {
  center_W_ = center_W;
  radius_m_ = safety_radius_m;
  inv_sigma_ = 1.0 / sigma;
}

double ObstacleSegmentCost::Intrusion(const double* a, const double* b) const {
  return radius_m_ - SegmentDistance({a[0], a[1]}, {b[0], b[1]}, center_W_);
}

bool ObstacleSegmentCost::Evaluate(double const* const* parameters, double* residuals,
                                   double** jacobians) const {
  const Vec2 a{parameters[0][0], parameters[0][1]};
  const Vec2 b{parameters[1][0], parameters[1][1]};
  double t = 0.0;
  const double d = SegmentDistance(a, b, center_W_, &t);
  const bool inside = d < radius_m_;
  residuals[0] = inside ? inv_sigma_ * (1.0 - d / radius_m_) : 0.0;
  if (jacobians == nullptr) return true;
  // Envelope theorem: with the closest point q = a + t (b - a), dd/da = -(1 - t) n and
  // dd/db = -t n, where n is the unit vector from q to the obstacle centre.
  double nx = 0.0, ny = 0.0;
  if (inside && d > 1e-12) {
    nx = (center_W_.x_m - (a.x_m + t * (b.x_m - a.x_m))) / d;
    ny = (center_W_.y_m - (a.y_m + t * (b.y_m - a.y_m))) / d;
  } else if (inside) {
    const double length = Distance(a, b);
    if (length > 1e-12) {
      nx = -(b.y_m - a.y_m) / length;
      ny = (b.x_m - a.x_m) / length;
    }
  }
  // r = (1 - d / R) / sigma  =>  dr/dd = -1 / (R sigma).
  const double scale = inv_sigma_ / radius_m_;
  const double weights[2] = {1.0 - t, t};
  for (int i = 0; i < 2; ++i) {
    if (jacobians[i] == nullptr) continue;
    jacobians[i][0] = scale * weights[i] * nx;
    jacobians[i][1] = scale * weights[i] * ny;
    jacobians[i][2] = 0.0;
  }
  return true;
}

void RobotObstacleCost::Set(const Vec2& center_W, double safety_radius_m, double sigma,
                            const Vec2& offset_P, const Sample& sample) {
  center_W_ = center_W;
  radius_m_ = safety_radius_m;
  inv_sigma_ = 1.0 / sigma;
  offset_P_ = offset_P;
  sample_ = sample;
}

Vec2 RobotObstacleCost::RobotCenter(const double* a, const double* b, double* along,
                                    Vec2* d_yaw) const {
  const double yaw = sample_.drive ? b[2] : a[2] + sample_.beta * WrapAngle(b[2] - a[2]);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Vec2& o = offset_P_;
  const Vec2 arm{c * o.x_m - s * o.y_m, s * o.x_m + c * o.y_m};
  if (d_yaw != nullptr) *d_yaw = {-arm.y_m, arm.x_m};
  double t = 0.0;  // a turn sample stands at a
  if (sample_.drive) {
    SegmentDistance({a[0] + arm.x_m, a[1] + arm.y_m}, {b[0] + arm.x_m, b[1] + arm.y_m}, center_W_,
                    &t);
  }
  if (along != nullptr) *along = t;
  return {(1.0 - t) * a[0] + t * b[0] + arm.x_m, (1.0 - t) * a[1] + t * b[1] + arm.y_m};
}

double RobotObstacleCost::Intrusion(const double* a, const double* b) const {
  return radius_m_ - Distance(RobotCenter(a, b, nullptr, nullptr), center_W_);
}

bool RobotObstacleCost::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  Vec2 d_yaw;
  double t = 0.0;
  const Vec2 q = RobotCenter(parameters[0], parameters[1], &t, &d_yaw);
  const double d = Distance(q, center_W_);
  const bool inside = d < radius_m_;
  residuals[0] = inside ? inv_sigma_ * (1.0 - d / radius_m_) : 0.0;
  if (jacobians == nullptr) return true;
  // n: unit vector from the robot's centre to the obstacle's; dr/dq = n / (R sigma). For the
  // drive, q is the segment's nearest point and the envelope theorem lets t stay fixed.
  double nx = 0.0, ny = 0.0;
  if (inside && d > 1e-12) {
    nx = (center_W_.x_m - q.x_m) / d;
    ny = (center_W_.y_m - q.y_m) / d;
  }
  const double scale = inv_sigma_ / radius_m_;
  const double along[2] = {1.0 - t, t};
  const double beta = sample_.drive ? 1.0 : sample_.beta;
  const double turn[2] = {1.0 - beta, beta};
  const double n_dot_yaw = nx * d_yaw.x_m + ny * d_yaw.y_m;
  for (int i = 0; i < 2; ++i) {
    if (jacobians[i] == nullptr) continue;
    jacobians[i][0] = scale * along[i] * nx;
    jacobians[i][1] = scale * along[i] * ny;
    jacobians[i][2] = scale * turn[i] * n_dot_yaw;
  }
  return true;
}

}  // namespace haul::planner::internal
