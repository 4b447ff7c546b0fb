#include "team_monitor.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <utility>

#include "haul/common/diff_drive.h"
#include "haul/planner/ros2_adapters.h"

namespace haul::planner {
namespace {

constexpr int64_t kNsPerS = 1000000000;

double AgeS(int64_t now_ns, int64_t then_ns) {
  return static_cast<double>(now_ns - then_ns) / static_cast<double>(kNsPerS);
}

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char text[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof(text), format, args);
  va_end(args);
  return text;
}

// Frames that arrived in the second before now_ns.
double RatePerS(const std::deque<int64_t>& arrivals, int64_t now_ns) {
  return static_cast<double>(std::count_if(arrivals.begin(), arrivals.end(),
                                           [now_ns](int64_t t) { return now_ns - t <= kNsPerS; }));
}

std::string Clip(std::string line) {
  if (line.size() > kMonitorWidth) line.resize(kMonitorWidth);
  return line;
}

std::string ClockText(int64_t wall_ns) {
  const std::time_t t = static_cast<std::time_t>(wall_ns / kNsPerS);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%H:%M:%S UTC", &tm);
  return text;
}

}  // namespace

std::string FaultNames(uint32_t bits) {
  static const std::pair<uint32_t, const char*> kNames[] = {
      {msg::kFaultCommandStale, "cmd_stale"}, {msg::kFaultCanBus, "can_bus"},
      {msg::kFaultLeftMotor, "left_motor"},   {msg::kFaultRightMotor, "right_motor"},
      {msg::kFaultLeftSilent, "left_silent"}, {msg::kFaultRightSilent, "right_silent"},
      {msg::kFaultBadCommand, "bad_command"}, {msg::kFaultUnsafeSetpoint, "unsafe_setpoint"},
  };
  std::string text;
  for (const auto& [bit, name] : kNames) {
    if (bits & bit) text += (text.empty() ? "" : ",") + std::string(name);
  }
  return text.empty() ? "-" : text;
}

TeamMonitor::TeamMonitor(const TeamConfig& config, uint32_t domain_id, std::string security)
    : config_(config), domain_id_(domain_id), security_(std::move(security)) {
  for (const RobotConfig& r : config_.robots) {
    Robot robot;
    robot.config = &r;
    robots_.push_back(robot);
  }
  mocap_.resize(config_.mocap.input == PoseSource::kRos2 ? 1 + config_.robots.size() : 1);
}

void TeamMonitor::OnStatus(const msg::RobotStatus& status, int64_t mono_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Robot& r : robots_) {
    if (r.config->id != status.robot_id || r.config->interface != RobotInterface::kHaul) continue;
    if (!msg::CheckRobotStatus(status).empty()) return;
    r.has_status = true;
    r.status = status;
    r.status_ns = mono_ns;
  }
}

void TeamMonitor::OnCommand(const msg::RobotCommand& command, int64_t mono_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Robot& r : robots_) {
    if (r.config->id != command.robot_id) continue;
    r.has_command = true;
    r.mode = command.mode;
    r.twist = command.mode == msg::RobotMode::kStop ? Twist2{} : command.twist;
    r.command_ns = mono_ns;
  }
}

void TeamMonitor::OnTwist(uint32_t robot_id, const msg::ros2::Twist& twist, int64_t mono_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Robot& r : robots_) {
    if (r.config->id != robot_id) continue;
    const bool zero = twist.linear.x == 0.0 && twist.angular.z == 0.0;
    r.has_command = true;
    r.mode = zero ? msg::RobotMode::kStop : msg::RobotMode::kDrive;
    r.twist = {twist.linear.x, twist.angular.z};
    r.command_ns = mono_ns;
  }
}

void TeamMonitor::OnOdometry(uint32_t robot_id, const msg::ros2::Odometry& odometry,
                             int64_t mono_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Robot& r : robots_) {
    if (r.config->id != robot_id) continue;
    msg::RobotStatus status;
    if (!StatusFromOdometry(*r.config, odometry, &status).empty()) return;
    r.has_status = true;
    r.status = status;
    r.status_ns = mono_ns;
  }
}

void TeamMonitor::OnPlan(const msg::PlanStatus& plan, int64_t mono_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  has_plan_ = true;
  plan_ = plan;
  plan_ns_ = mono_ns;
}

void TeamMonitor::Arrived(Mocap* m, int64_t mono_ns, uint64_t frame_number) {
  if (m->last_ns >= 0) {
    if (AgeS(mono_ns, m->last_ns) > config_.planner.mocap_timeout_s) ++m->stalls;
    if (frame_number > m->last_frame + 1) m->missing += frame_number - m->last_frame - 1;
  }
  m->last_ns = mono_ns;
  m->last_frame = frame_number;
  ++m->frames;
  m->arrivals.push_back(mono_ns);
  while (!m->arrivals.empty() && mono_ns - m->arrivals.front() > kNsPerS) m->arrivals.pop_front();
}

void TeamMonitor::OnMocap(const msg::MocapFrame& frame, int64_t mono_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  Arrived(&mocap_[0], mono_ns, frame.frame_number);
}

void TeamMonitor::OnPose(size_t body, const msg::ros2::PoseStamped& pose, int64_t mono_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (body >= mocap_.size() || !msg::ros2::CheckPoseStamped(pose).empty()) return;
  Arrived(&mocap_[body], mono_ns, mocap_[body].last_frame + 1);  // no counter on ROS 2 poses
}

std::string TeamMonitor::PlanLine(int64_t now_ns) const {
  if (!has_plan_) return "PLAN     no PlanStatus yet (is haul-planner running?)";
  const msg::PlanStatus& p = plan_;
  const std::string state = p.detail.substr(0, p.detail.find(':'));
  return Format(
      "PLAN     %s  step %u/%u  to goal %.3f m  solve %.3f ms  tick %.3f ms  %u iter  %s  "
      "%.2f s ago",
      state.c_str(), p.step, p.total_steps, p.distance_to_goal_m, p.solve_time_ms, p.tick_time_ms,
      p.iterations, msg::ToString(p.termination), AgeS(now_ns, plan_ns_));
}

std::string TeamMonitor::PayloadLine() const {
  if (!has_plan_) return "PAYLOAD  -";
  const Pose2& X = plan_.measured_pose;
  return Format("PAYLOAD  x %+.4f m  y %+.4f m  yaw %+.4f rad  (mocap frame %llu)", X.x_m, X.y_m,
                X.yaw_rad, static_cast<unsigned long long>(plan_.mocap_frame_number));
}

std::string TeamMonitor::MocapLine(int64_t now_ns) const {
  const double timeout = config_.planner.mocap_timeout_s;
  if (config_.mocap.input == PoseSource::kBridge) {
    const Mocap& m = mocap_[0];
    if (m.last_ns < 0) return "MOCAP    bridge haul/mocap_frame: no frame yet";
    return Format(
        "MOCAP    bridge haul/mocap_frame: %.0f Hz, %llu frames, %llu dropped, %llu stalls > "
        "%.2f s, last %.3f s ago",
        RatePerS(m.arrivals, now_ns), static_cast<unsigned long long>(m.frames),
        static_cast<unsigned long long>(m.missing), static_cast<unsigned long long>(m.stalls),
        timeout, AgeS(now_ns, m.last_ns));
  }
  // ROS 2 poses: the slowest body sets the rate (a body never heard of is the slowest).
  size_t slowest = 0;
  uint64_t stalls = 0;
  for (size_t i = 0; i < mocap_.size(); ++i) {
    stalls += mocap_[i].stalls;
    const double rate = RatePerS(mocap_[i].arrivals, now_ns);
    const double slowest_rate = RatePerS(mocap_[slowest].arrivals, now_ns);
    if (rate < slowest_rate ||
        (rate == slowest_rate && mocap_[i].last_ns < mocap_[slowest].last_ns)) {
      slowest = i;
    }
  }
  const Mocap& m = mocap_[slowest];
  const std::string body =
      slowest == 0 ? config_.payload_mocap_body : config_.robots[slowest - 1].mocap_body;
  const std::string topic = msg::ros2::PoseTopic(config_.mocap.ros_namespace, "<body>");
  if (m.last_ns < 0) return "MOCAP    ros2 " + topic + ": nothing yet from '" + body + "'";
  return Format("MOCAP    ros2 %s: %.0f Hz (slowest: %s), %llu stalls > %.2f s, last %.3f s ago",
                topic.c_str(), RatePerS(m.arrivals, now_ns), body.c_str(),
                static_cast<unsigned long long>(stalls), timeout, AgeS(now_ns, m.last_ns));
}

std::string TeamMonitor::RobotLine(const Robot& r, int64_t now_ns) const {
  const bool ros2 = r.config->interface == RobotInterface::kRos2;
  std::string state = ros2 ? "no odom" : "unheard";
  std::string faults = "-";
  std::string status_age = "-";
  std::string wheels = "-";
  if (r.has_status) {
    const double age = AgeS(now_ns, r.status_ns);
    const bool fresh = age <= config_.planner.robot_status_timeout_s;
    state = ros2 ? (fresh ? "alive" : "silent") : msg::ToString(r.status.state);
    faults = ros2 ? "-" : FaultNames(r.status.fault_bits);
    if (!fresh) faults = faults == "-" ? "stale" : "stale," + faults;
    status_age = Format("%.2f s", age);
    wheels = Format("%+6.2f / %+6.2f", r.status.left_wheel_radps, r.status.right_wheel_radps);
  }
  std::string command_age = "-";
  if (ros2 && r.has_command) command_age = Format("%.3f s", AgeS(now_ns, r.command_ns));
  if (!ros2 && r.has_status && r.status.command_age_ns >= 0) {
    command_age = Format("%.3f s", static_cast<double>(r.status.command_age_ns) * 1e-9);
  }
  std::string command = "-";
  if (r.has_command) {
    command = Format("%-5s %+.3f %+.3f", msg::ToString(r.mode), r.twist.linear_mps,
                     r.twist.angular_radps);
  }
  return Format("%5u %-4s  %-9s %-22s %-9s %-21s %-17s %s", r.config->id, ros2 ? "ros2" : "haul",
                state.c_str(), faults.c_str(), command_age.c_str(), command.c_str(), wheels.c_str(),
                status_age.c_str());
}

std::vector<std::string> TeamMonitor::Render(int64_t now_ns, int64_t wall_ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> lines;
  lines.push_back(Format("haul-monitor: team %s, %zu robots, DDS domain %u, %s   (q: quit)",
                         config_.team_name.c_str(), config_.robots.size(), domain_id_,
                         ClockText(wall_ns).c_str()));
  lines.push_back(security_);
  lines.push_back(PlanLine(now_ns));
  if (has_plan_) {
    const size_t colon = plan_.detail.find(": ");
    if (colon != std::string::npos) lines.push_back("         " + plan_.detail.substr(colon + 2));
  }
  lines.push_back(PayloadLine());
  lines.push_back(MocapLine(now_ns));
  lines.push_back("");
  lines.push_back(Format("%5s %-4s  %-9s %-22s %-9s %-21s %-17s %s", "ROBOT", "IF", "STATE",
                         "FAULTS", "CMD AGE", "COMMAND  v m/s  w r/s", "WHEELS L / R r/s",
                         "STATUS AGE"));
  for (const Robot& r : robots_) lines.push_back(RobotLine(r, now_ns));
  for (std::string& line : lines) line = Clip(line);
  return lines;
}

}  // namespace haul::planner
