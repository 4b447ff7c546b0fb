#pragma once
// What haul-monitor shows of a live team, free of DDS, terminals and real time: messages go in
// with the monotonic time they arrived, and Render() gives the lines of one screen.
//
//   haul::planner::TeamMonitor monitor(config, domain_id, participant.SecuritySummary());
//   monitor.OnStatus(status, mono_ns);     // from each DDS reader
//   for (const std::string& line : monitor.Render(now_mono_ns, now_wall_ns)) print(line);
//
// The screen (no escape codes; every line at most kMonitorWidth columns):
//   a title: team, robots, DDS domain, clock; whether DDS Security is on;
//   PLAN: the planner's state and reason, step k/N, distance to goal, solve and tick time of the
//     last PlanStatus, iterations, termination, and how old that status is;
//   PAYLOAD: the measured payload pose the last plan started from, and its mocap frame;
//   MOCAP: where poses come from, frames per second over the last second, dropouts (frames
//     missing from the frame counter, for the bridge) and stalls (gaps longer than
//     planner.mocap_timeout_s), the age of the last one;
//   one row per robot: id, interface (haul | ros2), state (the agent's; for a ROS 2 robot "alive"
//     while its Odometry is fresh), faults (fault bits by name, "stale" when the status is older
//     than robot_status_timeout_s), command age (as the agent reports it; for a ROS 2 robot the
//     age of the last Twist on its cmd_vel seen here), the last command (mode, v, w) and the
//     measured wheel speeds (RobotStatus, or from the Odometry twist).
// Thread-safe: the On* methods may run on DDS threads while Render runs on another.

#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "haul/idl/ros2_messages.h"

namespace haul::planner {

inline constexpr size_t kMonitorWidth = 120;

class TeamMonitor {
 public:
  // `domain_id`: the DDS domain being watched, for the title; `security`: a line saying whether
  // DDS Security is on and as whom (dds::Participant::SecuritySummary), shown under it.
  TeamMonitor(const TeamConfig& config, uint32_t domain_id, std::string security = "");

  void OnStatus(const msg::RobotStatus& status, int64_t mono_ns);
  void OnCommand(const msg::RobotCommand& command, int64_t mono_ns);
  void OnTwist(uint32_t robot_id, const msg::ros2::Twist& twist, int64_t mono_ns);
  void OnOdometry(uint32_t robot_id, const msg::ros2::Odometry& odometry, int64_t mono_ns);
  void OnPlan(const msg::PlanStatus& plan, int64_t mono_ns);
  void OnMocap(const msg::MocapFrame& frame, int64_t mono_ns);
  // A pose on the topic of body `body` (0: the payload, then the robots in team order).
  void OnPose(size_t body, const msg::ros2::PoseStamped& pose, int64_t mono_ns);

  std::vector<std::string> Render(int64_t now_ns, int64_t wall_ns) const;

 private:
  struct Robot {
    const RobotConfig* config = nullptr;
    bool has_status = false;
    msg::RobotStatus status;  // a ROS 2 robot's is made from its Odometry
    int64_t status_ns = 0;
    bool has_command = false;
    msg::RobotMode mode = msg::RobotMode::kStop;
    Twist2 twist;
    int64_t command_ns = 0;
  };
  struct Mocap {
    std::deque<int64_t> arrivals;  // the last second's, for the rate
    int64_t last_ns = -1;
    uint64_t last_frame = 0;
    uint64_t missing = 0;  // frame numbers skipped
    uint64_t stalls = 0;   // gaps longer than mocap_timeout_s
    uint64_t frames = 0;
  };

  void Arrived(Mocap* m, int64_t mono_ns, uint64_t frame_number);
  std::string PlanLine(int64_t now_ns) const;
  std::string PayloadLine() const;
  std::string MocapLine(int64_t now_ns) const;
  std::string RobotLine(const Robot& r, int64_t now_ns) const;

  const TeamConfig config_;
  const uint32_t domain_id_;
  const std::string security_;
  mutable std::mutex mutex_;
  std::vector<Robot> robots_;  // team order
  bool has_plan_ = false;
  msg::PlanStatus plan_;
  int64_t plan_ns_ = 0;
  std::vector<Mocap> mocap_;  // one for the bridge; one per body for ROS 2 poses
};

// Fault bits by name: "cmd_stale,left_motor"; "-" for none.
std::string FaultNames(uint32_t fault_bits);

}  // namespace haul::planner
