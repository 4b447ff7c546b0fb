#include "haul/sim/team_sim.h"

#include "haul/common/checks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace haul::sim {
namespace {

// Exact unicycle integration over dt.
void Integrate(const Twist2& twist, double dt_s, Pose2* X) {
  const double v = twist.linear_mps;
  const double w = twist.angular_radps;
  const double yaw1 = X->yaw_rad + w * dt_s;
  if (std::abs(w * dt_s) < 1e-9) {
    X->x_m += v * dt_s * std::cos(X->yaw_rad);
    X->y_m += v * dt_s * std::sin(X->yaw_rad);
  } else {
    X->x_m += v / w * (std::sin(yaw1) - std::sin(X->yaw_rad));
    X->y_m -= v / w * (std::cos(yaw1) - std::cos(X->yaw_rad));
  }
  X->yaw_rad = WrapAngle(yaw1);
}

}  // namespace

bool TeamSimOptions::IsValid(std::string* error) const {
  return CheckPositive("sim.dt_s", dt_s, error) &&
         CheckNonNegative("sim.motor_time_constant_s", motor_time_constant_s, error) &&
         CheckNonNegative("sim.wheel_speed_noise_radps", wheel_speed_noise_radps, error) &&
         CheckNonNegative("sim.slip_fraction", slip_fraction, error) &&
         (slip_fraction < 1.0 ||
          FailWith(error, "sim.slip_fraction must be < 1, got " + FormatValue(slip_fraction))) &&
         (!disturbance || CheckNonNegative("disturbance.time_s", disturbance->time_s, error));
}

Pose2 FitRigid(const std::vector<planner::RobotSpec>& robots, const std::vector<Pose2>& X_WR,
               double fallback_yaw_rad) {
  const double n = static_cast<double>(robots.size());
  Vec2 o_mean, p_mean;
  for (size_t i = 0; i < robots.size(); ++i) {
    o_mean.x_m += robots[i].offset_P.x_m / n;
    o_mean.y_m += robots[i].offset_P.y_m / n;
    p_mean.x_m += X_WR[i].x_m / n;
    p_mean.y_m += X_WR[i].y_m / n;
  }
  double dot = 0.0, cross = 0.0;
  for (size_t i = 0; i < robots.size(); ++i) {
    const double ox = robots[i].offset_P.x_m - o_mean.x_m;
    const double oy = robots[i].offset_P.y_m - o_mean.y_m;
    const double px = X_WR[i].x_m - p_mean.x_m;
    const double py = X_WR[i].y_m - p_mean.y_m;
    dot += ox * px + oy * py;
    cross += ox * py - oy * px;
  }
  const double yaw = std::hypot(dot, cross) > 1e-12 ? std::atan2(cross, dot) : fallback_yaw_rad;
  const Vec2 r = Rotate(yaw, o_mean);
  return {p_mean.x_m - r.x_m, p_mean.y_m - r.y_m, WrapAngle(yaw)};
}

TeamSim::TeamSim(std::vector<planner::RobotSpec> robots, const Pose2& X_WP_start,
                 const TeamSimOptions& options)
    : robots_(std::move(robots)), options_(options), X_WP_(X_WP_start), rng_(options.seed) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("TeamSim: " + error);
  if (robots_.empty()) throw std::invalid_argument("TeamSim: formation needs at least one robot");
  const std::vector<double>& yaws = options_.robot_start_yaw_rad;
  if (!yaws.empty() && yaws.size() != robots_.size()) {
    throw std::invalid_argument("TeamSim: robot_start_yaw_rad has " + std::to_string(yaws.size()) +
                                " values for " + std::to_string(robots_.size()) + " robots");
  }
  for (size_t i = 0; i < robots_.size(); ++i) {
    if (!robots_[i].IsValid("formation[" + std::to_string(i) + "]", &error)) {
      throw std::invalid_argument("TeamSim: " + error);
    }
    const Vec2 p = TransformPoint(X_WP_start, robots_[i].offset_P);
    X_WR_.push_back({p.x_m, p.y_m, yaws.empty() ? X_WP_start.yaw_rad : WrapAngle(yaws[i])});
  }
  actual_.assign(robots_.size(), {});
  carried_.assign(robots_.size(), true);
}

void TeamSim::Drive(const std::vector<planner::WheelSpeeds>& commands, double duration_s) {
  if (commands.size() != robots_.size()) {
    throw std::invalid_argument("TeamSim::Drive: " + std::to_string(commands.size()) +
                                " commands for " + std::to_string(robots_.size()) + " robots");
  }
  double left = duration_s;
  while (left > 1e-12) {
    const double dt = std::min(options_.dt_s, left);
    Step(commands, dt);
    left -= dt;
  }
}

void TeamSim::Step(const std::vector<planner::WheelSpeeds>& commands, double dt_s) {
  const double tau = options_.motor_time_constant_s;
  const double blend = tau > 0.0 ? 1.0 - std::exp(-dt_s / tau) : 1.0;
  const double sigma = options_.wheel_speed_noise_radps;
  for (size_t i = 0; i < robots_.size(); ++i) {
    planner::WheelSpeeds& a = actual_[i];
    a.left_radps += blend * (commands[i].left_radps - a.left_radps);
    a.right_radps += blend * (commands[i].right_radps - a.right_radps);
    planner::WheelSpeeds driven = a;
    driven.left_radps *= 1.0 - options_.slip_fraction;
    driven.right_radps *= 1.0 - options_.slip_fraction;
    if (sigma > 0.0) {
      driven.left_radps += sigma * noise_(rng_);
      driven.right_radps += sigma * noise_(rng_);
    }
    Integrate(planner::TwistFromWheelSpeeds(driven, robots_[i]), dt_s, &X_WR_[i]);
  }
  time_s_ += dt_s;
  FitPayload();
  ApplyDisturbanceIfDue();
}

void TeamSim::FitPayload() {
  if (std::find(carried_.begin(), carried_.end(), false) == carried_.end()) {
    X_WP_ = FitRigid(robots_, X_WR_, X_WP_.yaw_rad);
    return;
  }
  std::vector<planner::RobotSpec> robots;
  std::vector<Pose2> poses;
  for (size_t i = 0; i < robots_.size(); ++i) {
    if (!carried_[i]) continue;
    robots.push_back(robots_[i]);
    poses.push_back(X_WR_[i]);
  }
  if (!robots.empty()) X_WP_ = FitRigid(robots, poses, X_WP_.yaw_rad);
}

void TeamSim::Remove(size_t robot) {
  carried_.at(robot) = false;
  FitPayload();
}

void TeamSim::ApplyDisturbanceIfDue() {
  if (!options_.disturbance || disturbance_applied_ || time_s_ < options_.disturbance->time_s) {
    return;
  }
  Push(options_.disturbance->shift_W);
  disturbance_applied_ = true;
}

void TeamSim::Push(const Vec2& shift_W) {
  for (Pose2& X : X_WR_) {
    X.x_m += shift_W.x_m;
    X.y_m += shift_W.y_m;
  }
  X_WP_.x_m += shift_W.x_m;
  X_WP_.y_m += shift_W.y_m;
}

}  // namespace haul::sim
