#include "haul/sim/ros2_base.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

#include "haul/common/diff_drive.h"
#include "haul/robot_agent/agent.h"

namespace haul::sim {
namespace {

constexpr int64_t kRejectLogEveryNs = 1000000000;  // one rejection message a second at most

bool Finite(const msg::ros2::Twist& t) {
  return std::isfinite(t.linear.x) && std::isfinite(t.linear.y) && std::isfinite(t.linear.z) &&
         std::isfinite(t.angular.x) && std::isfinite(t.angular.y) && std::isfinite(t.angular.z);
}

}  // namespace

struct Ros2Base::State {
  State(const RobotConfig& r, can::CanBus& bus, const Clock& w)
      : robot(r), wall(w), agent(robot, bus, wall) {}

  const RobotConfig robot;
  const Clock& wall;
  agent::Agent agent;  // thread-safe on its own
  std::mutex mutex;    // guards what follows
  uint64_t sequence = 0;
  Ros2BaseCounters counters;
  int64_t last_reject_log_ns = -kRejectLogEveryNs;
  std::vector<std::string> log;
};

Ros2Base::Ros2Base(const RobotConfig& robot, can::CanBus& bus, const Clock& wall)
    : state_(std::make_unique<State>(robot, bus, wall)) {}

Ros2Base::~Ros2Base() = default;

std::vector<can::CanFilter> Ros2Base::ReceiveFilters(const RobotConfig& robot) {
  return agent::Agent::ReceiveFilters(robot);
}

void Ros2Base::Start(int64_t now_ns) { state_->agent.Start(now_ns); }

void Ros2Base::OnTwist(const msg::ros2::Twist& twist, int64_t now_ns) {
  State& s = *state_;
  const RobotConfig& r = s.robot;
  msg::RobotCommand c;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (!Finite(twist)) {  // out of range is clamped below; not finite cannot be
      ++s.counters.rejected;
      if (now_ns - s.last_reject_log_ns >= kRejectLogEveryNs) {
        s.log.push_back("cmd_vel dropped: " + msg::ros2::CheckTwist(twist) + " (" +
                        std::to_string(s.counters.rejected) + " so far)");
        s.last_reject_log_ns = now_ns;
      }
      return;
    }
    const double v = std::clamp(twist.linear.x, -r.max_linear_mps, r.max_linear_mps);
    const double w = std::clamp(twist.angular.z, -r.max_angular_radps, r.max_angular_radps);
    if (v != twist.linear.x || w != twist.angular.z) ++s.counters.clamped;
    ++s.counters.twists;
    c.robot_id = r.id;
    c.sequence_number = ++s.sequence;
    c.created_at_ns = s.wall.NowNs();
    c.expires_ns = c.created_at_ns + static_cast<int64_t>(r.cmd_timeout_s * 1e9);
    c.mode = (v == 0.0 && w == 0.0) ? msg::RobotMode::kStop : msg::RobotMode::kDrive;
    c.twist = {v, w};
  }
  s.agent.OnCommand(c, now_ns);
}

void Ros2Base::OnFrame(const can::CanFrame& frame, int64_t now_ns) {
  state_->agent.OnFrame(frame, now_ns);
}

void Ros2Base::Step(int64_t now_ns) { state_->agent.Step(now_ns); }
void Ros2Base::Stop(int64_t now_ns) { state_->agent.Stop(now_ns); }
bool Ros2Base::ready() const { return state_->agent.ready(); }
std::string Ros2Base::start_error() const { return state_->agent.start_error(); }

msg::ros2::Odometry Ros2Base::Odometry(int64_t now_ns) const {
  const State& s = *state_;
  const msg::RobotStatus status = s.agent.Status(now_ns);
  const Twist2 t = WheelsToTwist({status.left_wheel_radps, status.right_wheel_radps},
                                 {s.robot.wheel_radius_m, s.robot.wheel_separation_m});
  msg::ros2::Odometry o;
  o.header.stamp = msg::ros2::TimeFromNs(status.created_at_ns);
  o.header.frame_id = "odom";
  o.child_frame_id = "base_footprint";
  const Pose2& X = status.odom_pose;
  o.pose.pose.position = {X.x_m, X.y_m, 0.0};
  o.pose.pose.orientation = {0.0, 0.0, std::sin(0.5 * X.yaw_rad), std::cos(0.5 * X.yaw_rad)};
  o.twist.twist.linear.x = t.linear_mps;
  o.twist.twist.angular.z = t.angular_radps;
  return o;
}

Ros2BaseCounters Ros2Base::counters() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->counters;
}

std::vector<std::string> Ros2Base::TakeLog() {
  std::vector<std::string> lines = state_->agent.TakeLog();
  std::lock_guard<std::mutex> lock(state_->mutex);
  for (std::string& line : state_->log) lines.push_back(std::move(line));
  state_->log.clear();
  return lines;
}

}  // namespace haul::sim
