// haul-monitor: a terminal view of the live team (team_monitor.h says what it shows), a few
// times a second, over the team's DDS profiles and participant profile, and with DDS Security
// when the team file turns it on (as the read-only monitor role). It only reads: each robot's
// RobotStatus and RobotCommand, PlanStatus, MocapFrame, and for the ROS 2 parts of the team the
// robots' cmd_vel and odom and the mocap driver's poses, with haul's reader QoS or best effort.
// With security on, the monitor role may not read commands (deploy/security/README.md): the
// command column then shows only the command age the agents report.
//
//   haul-monitor --config FILE [--domain ID] [--rate-hz R] [--frames N | --once] [--plain]
//
// On a terminal it draws in place (ANSI: alternate screen, cursor home) and quits on 'q' (or
// SIGINT/SIGTERM), restoring the terminal. --plain, or stdout not a terminal, prints each frame
// as plain lines followed by a blank line. --frames N stops after N frames; --once waits one
// second for data and prints one frame. Exit: 0, 2 usage or team file, 1 DDS failure.

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/clock.h"
#include "haul/common/dds.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/ros2_messages.h"
#include "haul/idl/topics.h"
#include "haul/planner/ros2_adapters.h"
#include "team_monitor.h"

namespace {

namespace msg = haul::msg;

constexpr haul::Bound kRefreshRateHz{0.5, 30, "Hz"};
constexpr haul::Bound kFrames{1, 1e9, "frames"};

struct Args {
  std::string config;
  int domain_id = -1;
  double rate_hz = 4.0;
  int frames = 0;  // 0: until q
  bool once = false;
  bool plain = false;
};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-monitor",
                    "--config FILE [--domain ID] [--rate-hz R] [--frames N | --once] [--plain]");
  flags
      .Text("--config", "FILE", &a->config,
            "team file (robots, their interfaces and namespaces, DDS profiles)")
      .Require()
      .Integer("--domain", "ID", &a->domain_id, haul::bounds::kDomainId,
               "DDS domain 0..232 (default: dds.domain_id of the team file)")
      .Number("--rate-hz", "R", &a->rate_hz, kRefreshRateHz,
              "screen refreshes per second, 0.5..30 (default 4)")
      .Integer("--frames", "N", &a->frames, kFrames, "stop after N frames")
      .Switch("--once", &a->once, "wait 1 s for data, print one frame, exit")
      .Switch("--plain", &a->plain, "no escape codes: each frame as lines, then a blank line")
      .Footer("keys: q quits\nexit: 0 done, 2 usage or team file, 1 DDS failure\n");
  return flags;
}

// Keys without Enter and without echo while the monitor runs; restored however it ends.
class RawKeyboard {
 public:
  RawKeyboard() : active_(isatty(STDIN_FILENO) && tcgetattr(STDIN_FILENO, &saved_) == 0) {
    if (!active_) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  }
  ~RawKeyboard() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawKeyboard(const RawKeyboard&) = delete;
  RawKeyboard& operator=(const RawKeyboard&) = delete;

  // Waits up to timeout_ms for input; true when 'q' was pressed.
  bool QuitPressed(int timeout_ms) const {
    if (!active_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
      return false;
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return false;
    char keys[16];
    const ssize_t n = read(STDIN_FILENO, keys, sizeof(keys));
    for (ssize_t i = 0; i < n; ++i) {
      if (keys[i] == 'q' || keys[i] == 'Q') return true;
    }
    return false;
  }

 private:
  termios saved_{};
  bool active_;
};

// The alternate screen while drawing in place; the normal one back at the end.
class Screen {
 public:
  explicit Screen(bool ansi) : ansi_(ansi) {
    if (ansi_) std::fputs("\x1b[?1049h\x1b[?25l", stdout);
  }
  ~Screen() {
    if (ansi_) std::fputs("\x1b[?25h\x1b[?1049l", stdout);
    std::fflush(stdout);
  }
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;

  void Draw(const std::vector<std::string>& lines) const {
    std::string out = ansi_ ? "\x1b[H" : "";
    for (const std::string& line : lines) out += line + (ansi_ ? "\x1b[K\n" : "\n");
    out += ansi_ ? "\x1b[J" : "\n";
    std::fputs(out.c_str(), stdout);
    std::fflush(stdout);
  }

 private:
  bool ansi_;
};

// Every reader the monitor needs for this team, feeding `monitor`.
class MonitorLinks {
 public:
  MonitorLinks(haul::dds::Participant& p, const haul::TeamConfig& config,
               haul::planner::TeamMonitor* monitor, const haul::Clock& mono)
      : plan_(p, [monitor, &mono](const msg::PlanStatus& s) { monitor->OnPlan(s, mono.NowNs()); }) {
    std::vector<uint32_t> haul_ids;
    for (const haul::RobotConfig& r : config.robots) {
      if (r.interface == haul::RobotInterface::kHaul) {
        haul_ids.push_back(r.id);
        continue;
      }
      const uint32_t id = r.id;
      twists_.push_back(std::make_unique<msg::Subscriber<msg::ros2::Twist>>(
          p,
          [monitor, &mono, id](const msg::ros2::Twist& t) {
            monitor->OnTwist(id, t, mono.NowNs());
          },
          Sensor(msg::ros2::CmdVelTopic(r.ros_namespace))));
      odometry_.push_back(std::make_unique<msg::Subscriber<msg::ros2::Odometry>>(
          p,
          [monitor, &mono, id](const msg::ros2::Odometry& o) {
            monitor->OnOdometry(id, o, mono.NowNs());
          },
          Sensor(msg::ros2::OdomTopic(r.ros_namespace))));
    }
    if (!haul_ids.empty()) {
      statuses_ = std::make_unique<msg::TeamStatusSubscriber>(
          p, haul_ids,
          [monitor, &mono](const msg::RobotStatus& s) { monitor->OnStatus(s, mono.NowNs()); });
    }
    for (uint32_t id : haul_ids) {
      if (p.security().enabled) break;  // the monitor role may not read commands
      commands_.push_back(std::make_unique<msg::Subscriber<msg::RobotCommand>>(
          p, [monitor, &mono](const msg::RobotCommand& c) { monitor->OnCommand(c, mono.NowNs()); },
          msg::TopicOptions{msg::RobotCommandTopic(id)}));
    }
    if (config.mocap.input == haul::PoseSource::kBridge) {
      mocap_ = std::make_unique<msg::Subscriber<msg::MocapFrame>>(
          p, [monitor, &mono](const msg::MocapFrame& f) { monitor->OnMocap(f, mono.NowNs()); });
      return;
    }
    const std::vector<std::string> bodies = haul::planner::PoseBodies(config);
    for (size_t i = 0; i < bodies.size(); ++i) {
      poses_.push_back(std::make_unique<msg::Subscriber<msg::ros2::PoseStamped>>(
          p,
          [monitor, &mono, i](const msg::ros2::PoseStamped& s) {
            monitor->OnPose(i, s, mono.NowNs());
          },
          Sensor(msg::ros2::PoseTopic(config.mocap.ros_namespace, bodies[i]))));
    }
  }

 private:
  // A passive reader on a ROS 2 topic: best effort matches any writer and costs it nothing.
  static msg::TopicOptions Sensor(const std::string& topic) {
    msg::TopicOptions o;
    o.topic = topic;
    o.qos_profile = "ros2_sensor_reader";
    return o;
  }

  msg::Subscriber<msg::PlanStatus> plan_;
  std::unique_ptr<msg::TeamStatusSubscriber> statuses_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::RobotCommand>>> commands_;
  std::unique_ptr<msg::Subscriber<msg::MocapFrame>> mocap_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::ros2::Twist>>> twists_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::ros2::Odometry>>> odometry_;
  std::vector<std::unique_ptr<msg::Subscriber<msg::ros2::PoseStamped>>> poses_;
};

haul::Outcome Run(const Args& args, const haul::TeamConfig& config, const haul::StopSignal& stop) {
  haul::dds::ParticipantOptions po = haul::ParticipantOptionsFor(
      config, haul::dds::kMonitorRole, "haul-monitor " + config.team_name);
  if (args.domain_id >= 0) po.domain_id = static_cast<uint32_t>(args.domain_id);
  haul::dds::Participant participant(po);
  const haul::MonotonicClock mono;
  const haul::WallClock wall;
  haul::planner::TeamMonitor monitor(config, po.domain_id, participant.SecuritySummary());
  MonitorLinks links(participant, config, &monitor, mono);
  if (args.once) std::this_thread::sleep_for(std::chrono::seconds(1));
  const bool ansi = !args.plain && isatty(STDOUT_FILENO);
  const RawKeyboard keyboard;
  const Screen screen(ansi);
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / args.rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (int frame = 0; !stop.Requested() && (args.frames == 0 || frame < args.frames); ++frame) {
    screen.Draw(monitor.Render(mono.NowNs(), wall.NowNs()));
    if (args.frames != 0 && frame + 1 >= args.frames) break;
    next += period;
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(
        next - std::chrono::steady_clock::now());
    if (keyboard.QuitPressed(std::max<int>(0, static_cast<int>(wait.count())))) break;
  }
  return haul::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) -> haul::Outcome {
    if (args.once) args.frames = 1;
    const haul::TeamConfig config = haul::LoadTeamConfig(args.config);
    try {
      return Run(args, config, stop);
    } catch (const haul::dds::DdsError& e) {
      return {haul::kExitRuntime, std::string("DDS: ") + e.what()};
    }
  });
}
