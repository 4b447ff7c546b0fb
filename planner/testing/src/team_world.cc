#include "haul/planner/testing/team_world.h"

#include <cmath>

namespace haul::planner::testing {

TeamWorld::TeamWorld(const TeamConfig& config, const Pose2& X_WP, double robot_yaw_offset_rad)
    : payload_body_(config.payload_mocap_body), last_payload_W_(X_WP) {
  for (const RobotConfig& r : config.robots) {
    Robot robot;
    robot.body = r.mocap_body;
    robot.offset_P = r.formation_m.value_or(Vec2{});
    const Vec2 p = TransformPoint(X_WP, robot.offset_P);
    robot.X_W = {p.x_m, p.y_m, WrapAngle(X_WP.yaw_rad + robot_yaw_offset_rad)};
    robots_[r.id] = robot;
    ids_.push_back(r.id);
  }
}

void TeamWorld::Apply(const msg::RobotCommand& command, int64_t wall_ns) {
  auto it = robots_.find(command.robot_id);
  if (it == robots_.end() || command.expires_ns < wall_ns) return;
  Robot& r = it->second;
  if (r.has_command && command.sequence_number <= r.command.sequence_number) return;
  r.command = command;
  r.has_command = true;
}

void TeamWorld::Step(double dt_s, int64_t wall_ns) {
  for (auto& [id, r] : robots_) {
    if (r.frozen || !r.has_command || r.command.expires_ns < wall_ns ||
        r.command.mode == msg::RobotMode::kStop) {
      continue;
    }
    const double v = r.command.twist.linear_mps;
    const double w = r.command.twist.angular_radps;
    const double yaw = r.X_W.yaw_rad;
    if (std::abs(w) < 1e-9) {
      r.X_W.x_m += v * dt_s * std::cos(yaw);
      r.X_W.y_m += v * dt_s * std::sin(yaw);
    } else {
      r.X_W.x_m += v / w * (std::sin(yaw + w * dt_s) - std::sin(yaw));
      r.X_W.y_m -= v / w * (std::cos(yaw + w * dt_s) - std::cos(yaw));
    }
    r.X_W.yaw_rad = WrapAngle(yaw + w * dt_s);
  }
  last_payload_W_ = payload_W();
}

// Least-squares rigid fit (2-D Procrustes) of the offsets onto the positions of the robots that
// still carry the payload (frozen robots have let go of it; all of them when none is left).
Pose2 TeamWorld::payload_W() const {
  std::vector<const Robot*> carriers;
  for (const auto& [id, r] : robots_) {
    if (!r.frozen) carriers.push_back(&r);
  }
  if (carriers.empty()) {
    for (const auto& [id, r] : robots_) carriers.push_back(&r);
  }
  Vec2 mean_P, mean_W;
  const double n = static_cast<double>(carriers.size());
  for (const Robot* r : carriers) {
    mean_P = {mean_P.x_m + r->offset_P.x_m / n, mean_P.y_m + r->offset_P.y_m / n};
    mean_W = {mean_W.x_m + r->X_W.x_m / n, mean_W.y_m + r->X_W.y_m / n};
  }
  double dot = 0.0, cross = 0.0;
  for (const Robot* r : carriers) {
    const Vec2 a{r->offset_P.x_m - mean_P.x_m, r->offset_P.y_m - mean_P.y_m};
    const Vec2 b{r->X_W.x_m - mean_W.x_m, r->X_W.y_m - mean_W.y_m};
    dot += a.x_m * b.x_m + a.y_m * b.y_m;
    cross += a.x_m * b.y_m - a.y_m * b.x_m;
  }
  const double yaw =
      (dot * dot + cross * cross) > 1e-12 ? std::atan2(cross, dot) : last_payload_W_.yaw_rad;
  const Vec2 turned = Rotate(yaw, mean_P);
  return {mean_W.x_m - turned.x_m, mean_W.y_m - turned.y_m, yaw};
}

msg::MocapFrame TeamWorld::Frame(int64_t received_ns) {
  msg::MocapFrame frame;
  frame.frame_number = ++frame_number_;
  frame.capture_time_ns = received_ns;
  frame.received_time_ns = received_ns;
  auto body = [](const std::string& name, const Pose2& X) {
    msg::MocapRigidBody b;
    b.name = name;
    b.x_m = X.x_m;
    b.y_m = X.y_m;
    b.qz = std::sin(0.5 * X.yaw_rad);
    b.qw = std::cos(0.5 * X.yaw_rad);
    b.tracking_valid = true;
    return b;
  };
  frame.bodies.push_back(body(payload_body_, payload_W()));
  for (uint32_t id : ids_) frame.bodies.push_back(body(robots_.at(id).body, robots_.at(id).X_W));
  return frame;
}

msg::RobotStatus TeamWorld::Status(uint32_t robot_id, int64_t wall_ns) const {
  const Robot& r = robots_.at(robot_id);
  msg::RobotStatus s;
  s.robot_id = robot_id;
  s.created_at_ns = wall_ns;
  s.state = r.has_command ? msg::AgentState::kActive : msg::AgentState::kIdle;
  s.odom_pose = r.X_W;
  s.last_command_sequence = r.has_command ? r.command.sequence_number : 0;
  s.command_age_ns = r.has_command ? wall_ns - r.command.created_at_ns : -1;
  return s;
}

}  // namespace haul::planner::testing
