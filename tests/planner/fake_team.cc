// haul-fake-team: a team under a payload on DDS, for haul-planner's cross-process tests and
// benchmark. It publishes MocapFrame as haul-mocap-bridge would (payload and every robot body,
// 100 Hz) and one RobotStatus per robot as each haul-agent would (50 Hz), takes RobotCommand
// like the agents (expired and old-sequence commands dropped) and integrates the commanded
// twists kinematically (planner/test/team_world.h), so the payload moves.
//
//   haul-fake-team --config FILE --domain ID [--duration-s S] [--no-agent ID] [--hide-body NAME]
//                  [--stall-at-s S --stall-for-s S] [--robot-yaw-rad A]
//                  [--lose-agent ID --lose-at-s S]
//
// --no-agent ID: robot ID has no agent (no status, never moves). --hide-body NAME: that rigid
// body is never in the mocap frames. --stall-at-s: mocap frames
// stop for --stall-for-s seconds, counted from the first command received. It prints one line
// per second with the payload pose, a line on the stall ("stall: ..."), and at exit the final
// payload pose ("final payload ..."). --lose-agent: robot ID's agent dies (status stops, robot
// stands still) --lose-at-s after the first command; "loss: ..." lines say when every other
// robot was commanded STOP and how many commands the lost robot got afterwards.
// Exit 0; 2 on bad arguments; 1 when DDS cannot start.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "team_world.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct Args {
  std::string config;
  int domain_id = 0;
  double duration_s = 60.0;
  std::set<uint32_t> no_agent;
  std::set<std::string> hidden_bodies;  // never in the mocap stream
  double stall_at_s = -1.0;
  double stall_for_s = 0.0;
  double robot_yaw_rad = 0.0;
  uint32_t lose_id = 0;  // this robot's agent dies (no more status, robot stops) at lose_at_s
  double lose_at_s = 0.0;
};

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "haul-fake-team: %s\n"
               "usage: haul-fake-team --config FILE --domain ID [--duration-s S] [--no-agent ID]\n"
               "       [--hide-body NAME]\n"
               "       [--stall-at-s S --stall-for-s S] [--robot-yaw-rad A]\n"
               "       [--lose-agent ID --lose-at-s S]\n",
               error.c_str());
  std::exit(2);
}

double Number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') Usage(flag + ": expected a number, got '" + text + "'");
  return v;
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) Usage(flag + ": missing value");
    const std::string value = argv[++i];
    if (flag == "--config") {
      a.config = value;
    } else if (flag == "--domain") {
      a.domain_id = static_cast<int>(Number(flag, value));
    } else if (flag == "--duration-s") {
      a.duration_s = Number(flag, value);
    } else if (flag == "--hide-body") {
      a.hidden_bodies.insert(value);
    } else if (flag == "--no-agent") {
      a.no_agent.insert(static_cast<uint32_t>(Number(flag, value)));
    } else if (flag == "--stall-at-s") {
      a.stall_at_s = Number(flag, value);
    } else if (flag == "--stall-for-s") {
      a.stall_for_s = Number(flag, value);
    } else if (flag == "--lose-agent") {
      a.lose_id = static_cast<uint32_t>(Number(flag, value));
    } else if (flag == "--lose-at-s") {
      a.lose_at_s = Number(flag, value);
    } else if (flag == "--robot-yaw-rad") {
      a.robot_yaw_rad = Number(flag, value);
    } else {
      Usage("unknown flag " + flag);
    }
  }
  if (a.config.empty()) Usage("--config is required");
  return a;
}

// What the team saw of the commands during a mocap stall.
struct StallRecord {
  bool active = false;
  bool reported = false;
  double started_s = 0.0;
  haul::Pose2 payload_at_start;
  double last_moving_command_s = -1.0;  // last non-STOP command received during the stall
};

// The agents' side of the per-robot topics: one status writer and one command reader each.
class AgentTopics {
 public:
  AgentTopics(haul::dds::Participant& participant, const haul::TeamConfig& config,
              const std::function<void(const haul::msg::RobotCommand&)>& on_command) {
    for (const haul::RobotConfig& r : config.robots) {
      status_[r.id] = std::make_unique<haul::msg::Publisher<haul::msg::RobotStatus>>(
          participant, haul::msg::TopicOptions{haul::msg::RobotStatusTopic(r.id)});
      commands_.push_back(std::make_unique<haul::msg::Subscriber<haul::msg::RobotCommand>>(
          participant,
          [id = r.id, on_command](const haul::msg::RobotCommand& c) {
            if (c.robot_id == id) on_command(c);
          },
          haul::msg::TopicOptions{haul::msg::RobotCommandTopic(r.id)}));
    }
  }
  void Publish(const haul::msg::RobotStatus& s) {
    const auto it = status_.find(s.robot_id);
    if (it != status_.end()) it->second->Publish(s);
  }

 private:
  std::map<uint32_t, std::unique_ptr<haul::msg::Publisher<haul::msg::RobotStatus>>> status_;
  std::vector<std::unique_ptr<haul::msg::Subscriber<haul::msg::RobotCommand>>> commands_;
};

class FakeTeam {
 public:
  FakeTeam(const Args& args, const haul::TeamConfig& config)
      : args_(args), config_(config), world_(config, haul::Pose2{}, args.robot_yaw_rad) {
    for (uint32_t id : args.no_agent) world_.Freeze(id);
  }

  void OnCommand(const haul::msg::RobotCommand& c) {
    if (args_.no_agent.count(c.robot_id)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    world_.Apply(c, wall_.NowNs());
    if (first_command_s_ < 0) first_command_s_ = Now();
    if (stall_.active && c.mode != haul::msg::RobotMode::kStop) {
      stall_.last_moving_command_s = Now();
    }
    if (lost_at_s_ >= 0) RecordAfterLoss(c);
  }

  void Run(haul::msg::Publisher<haul::msg::MocapFrame>& mocap, AgentTopics& status) {
    constexpr double kPeriodS = 0.01;
    auto next = std::chrono::steady_clock::now();
    int tick = 0;
    while (!g_stop && Now() < args_.duration_s) {
      haul::msg::MocapFrame frame;
      bool publish_frame = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        world_.Step(kPeriodS, wall_.NowNs());
        publish_frame = UpdateStall();
        UpdateLoss();
        if (publish_frame) frame = VisibleFrame();
        if (tick % 2 == 0) PublishStatuses(status);
        if (tick % 100 == 0) Print("t");
      }
      if (publish_frame) mocap.Publish(frame);
      ++tick;
      next += std::chrono::milliseconds(10);
      std::this_thread::sleep_until(next);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (lost_at_s_ >= 0) {
      std::printf("fake-team: loss: %d commands to the lost robot %u later than 0.5 s after\n",
                  late_commands_to_lost_, args_.lose_id);
    }
    Print("final payload");
  }

 private:
  double Now() const { return static_cast<double>(mono_.NowNs() - start_ns_) * 1e-9; }

  // True when a frame is due (not in a stall).
  bool UpdateStall() {
    if (args_.stall_at_s < 0 || first_command_s_ < 0 || stall_.reported) return true;
    const double since = Now() - first_command_s_;
    if (!stall_.active && since >= args_.stall_at_s) {
      stall_.active = true;
      stall_.started_s = Now();
      stall_.payload_at_start = world_.payload_W();
      std::printf("fake-team: stall: mocap frames stop at %.2f s\n", Now());
    }
    if (stall_.active && since >= args_.stall_at_s + args_.stall_for_s) {
      stall_.active = false;
      stall_.reported = true;
      const haul::Pose2 p = world_.payload_W();
      const double moved =
          haul::Distance(haul::Position(p), haul::Position(stall_.payload_at_start));
      const double last =
          stall_.last_moving_command_s < 0 ? -1.0 : stall_.last_moving_command_s - stall_.started_s;
      std::printf(
          "fake-team: stall: %.2f s without frames; last moving command %.3f s after the stall "
          "began (-1: none); payload moved %.4f m during the stall\n",
          args_.stall_for_s, last, moved);
      std::fflush(stdout);
    }
    return !stall_.active;
  }

  haul::msg::MocapFrame VisibleFrame() {
    haul::msg::MocapFrame frame = world_.Frame(wall_.NowNs());
    auto hidden = [this](const haul::msg::MocapRigidBody& b) {
      return args_.hidden_bodies.count(b.name) > 0;
    };
    frame.bodies.erase(std::remove_if(frame.bodies.begin(), frame.bodies.end(), hidden),
                       frame.bodies.end());
    return frame;
  }

  void UpdateLoss() {
    if (args_.lose_id == 0 || first_command_s_ < 0 || lost_at_s_ >= 0) return;
    if (Now() - first_command_s_ < args_.lose_at_s) return;
    lost_at_s_ = Now();
    world_.Freeze(args_.lose_id);
    std::printf("fake-team: loss: robot %u's agent dies at %.2f s\n", args_.lose_id, Now());
  }

  // When every other robot has been sent STOP since the loss, prints how long that took.
  void RecordAfterLoss(const haul::msg::RobotCommand& c) {
    if (c.robot_id == args_.lose_id) {
      if (Now() - lost_at_s_ > 0.5) ++late_commands_to_lost_;
      return;
    }
    if (stopped_reported_ || c.mode != haul::msg::RobotMode::kStop) return;
    stopped_after_loss_.insert(c.robot_id);
    if (stopped_after_loss_.size() + 1 + args_.no_agent.size() < world_.ids().size()) return;
    stopped_reported_ = true;
    std::printf("fake-team: loss: every other robot commanded STOP %.3f s after the loss\n",
                Now() - lost_at_s_);
    std::fflush(stdout);
  }

  void PublishStatuses(AgentTopics& status) {
    for (uint32_t id : world_.ids()) {
      const bool dead = args_.no_agent.count(id) || (id == args_.lose_id && lost_at_s_ >= 0);
      if (!dead) status.Publish(world_.Status(id, wall_.NowNs()));
    }
  }

  void Print(const char* what) {
    const haul::Pose2 p = world_.payload_W();
    const double d = haul::Distance(haul::Position(p), haul::Position(config_.planner.goal));
    std::printf("fake-team: %s %.2f s: payload (%.4f, %.4f, %.4f), %.4f m from the goal\n", what,
                Now(), p.x_m, p.y_m, p.yaw_rad, d);
    std::fflush(stdout);
  }

  const Args& args_;
  const haul::TeamConfig& config_;
  haul::MonotonicClock mono_;
  haul::WallClock wall_;
  int64_t start_ns_ = mono_.NowNs();
  std::mutex mutex_;
  haul::planner::testing::TeamWorld world_;
  double first_command_s_ = -1.0;
  StallRecord stall_;
  double lost_at_s_ = -1.0;
  std::set<uint32_t> stopped_after_loss_;
  bool stopped_reported_ = false;
  int late_commands_to_lost_ = 0;
};

int Run(const Args& args, const haul::TeamConfig& config, const haul::dds::ParticipantOptions& po) {
  haul::dds::Participant participant(po);
  FakeTeam team(args, config);
  haul::msg::Publisher<haul::msg::MocapFrame> mocap(participant);
  AgentTopics agents(participant, config,
                     [&team](const haul::msg::RobotCommand& c) { team.OnCommand(c); });
  std::printf("fake-team: %zu robots, domain %d, mocap writer QoS: %s\n", config.robots.size(),
              args.domain_id, mocap.QosSummary().c_str());
  std::fflush(stdout);
  team.Run(mocap, agents);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  haul::TeamConfig config;
  try {
    config = haul::LoadTeamConfig(args.config);
  } catch (const haul::ConfigError& e) {
    Usage(e.what());
  }
  haul::dds::ParticipantOptions po;
  po.domain_id = static_cast<uint32_t>(args.domain_id);
  po.profiles_file = config.dds.profiles_file;
  po.participant_profile = config.dds.participant_profile;
  po.name = "haul-fake-team";  // plays the bridge and every agent: no one identity (no security)
  try {
    return Run(args, config, po);
  } catch (const haul::dds::DdsError& e) {
    std::fprintf(stderr, "haul-fake-team: DDS: %s\n", e.what());
    return 1;
  }
}
