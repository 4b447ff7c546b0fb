// haul-fake-team: a team under a payload on DDS, for haul-planner's cross-process tests and
// benchmark. It publishes MocapFrame as haul-mocap-bridge would (payload and every robot body,
// 100 Hz) and one RobotStatus per robot as each haul-agent would (50 Hz), takes RobotCommand
// like the agents (expired and old-sequence commands dropped) and integrates the commanded
// twists kinematically (haul/planner/testing/team_world.h), so the payload moves.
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
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "haul/planner/testing/team_world.h"

namespace {


struct Args {
  std::string config;
  int domain_id = 0;
  double duration_s = 60.0;
  std::set<uint32_t> no_agent;
  std::vector<std::string> hidden_bodies;  // never in the mocap stream
  double stall_at_s = -1.0;
  double stall_for_s = 0.0;
  double robot_yaw_rad = 0.0;
  uint32_t lose_id = 0;  // this robot's agent dies (no more status, robot stops) at lose_at_s
  double lose_at_s = 0.0;
};

// A robot id as Flags::Integer reads it, into the uint32_t the topics use; "" or the error.
std::string ReadRobotId(const std::string& text, uint32_t* id) {
  long long whole = 0;
  std::string error;
  if (haul::ParseWhole(text, haul::bounds::kRobotId, &whole, &error)) {
    *id = static_cast<uint32_t>(whole);
  }
  return error;
}

// The flags into `a`; --no-agent, which may be given more than once, into `no_agent`.
haul::Flags MakeFlags(Args* a, std::vector<std::string>* no_agent) {
  haul::Flags flags("haul-fake-team",
                    "--config FILE --domain ID [--duration-s S] [--no-agent ID]\n"
                    "       [--hide-body NAME]\n"
                    "       [--stall-at-s S --stall-for-s S] [--robot-yaw-rad A]\n"
                    "       [--lose-agent ID --lose-at-s S]");
  flags.Text("--config", "FILE", &a->config, "team file")
      .Require()
      .Integer("--domain", "ID", &a->domain_id, haul::bounds::kDomainId, "DDS domain (0)")
      .Number("--duration-s", "S", &a->duration_s, haul::bounds::kDurationS,
              "stop after S seconds (60)")
      .Texts("--no-agent", "ID", no_agent, "robot ID has no agent (no status, never moves)")
      .Texts("--hide-body", "NAME", &a->hidden_bodies,
             "that rigid body is never in the mocap frames")
      .Number("--stall-at-s", "S", &a->stall_at_s, haul::bounds::kEventTimeS,
              "mocap frames stop S s after the first command received")
      .Number("--stall-for-s", "S", &a->stall_for_s, haul::bounds::kEventTimeS, "for S seconds")
      .Number("--robot-yaw-rad", "A", &a->robot_yaw_rad, haul::bounds::kAngleRad,
              "every robot's heading offset from the payload's (0)")
      .Custom(
          "--lose-agent", "ID", [a](const std::string& v) { return ReadRobotId(v, &a->lose_id); },
          "robot ID's agent dies (status stops, robot stands still)")
      .Number("--lose-at-s", "S", &a->lose_at_s, haul::bounds::kEventTimeS,
              "S s after the first command")
      .Footer("exit: 0 done, 2 bad arguments or team file, 1 when DDS cannot start\n");
  return flags;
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
  FakeTeam(const Args& args, const haul::TeamConfig& config, const haul::StopSignal& stop)
      : args_(args),
        config_(config),
        stop_(stop),
        world_(config, haul::Pose2{}, args.robot_yaw_rad) {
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
    while (!stop_.Requested() && Now() < args_.duration_s) {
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
    const std::vector<std::string>& names = args_.hidden_bodies;
    auto hidden = [&names](const haul::msg::MocapRigidBody& b) {
      return std::find(names.begin(), names.end(), b.name) != names.end();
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
  const haul::StopSignal& stop_;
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

haul::Outcome Run(const Args& args, const haul::TeamConfig& config, const haul::StopSignal& stop) {
  haul::dds::ParticipantOptions po;
  po.domain_id = static_cast<uint32_t>(args.domain_id);
  po.profiles_file = config.dds.profiles_file;
  po.participant_profile = config.dds.participant_profile;
  po.name = "haul-fake-team";  // plays the bridge and every agent: no one identity (no security)
  haul::dds::Participant participant(po);
  FakeTeam team(args, config, stop);
  haul::msg::Publisher<haul::msg::MocapFrame> mocap(participant);
  AgentTopics agents(participant, config,
                     [&team](const haul::msg::RobotCommand& c) { team.OnCommand(c); });
  std::printf("fake-team: %zu robots, domain %d, mocap writer QoS: %s\n", config.robots.size(),
              args.domain_id, mocap.QosSummary().c_str());
  std::fflush(stdout);
  team.Run(mocap, agents);
  return haul::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::vector<std::string> no_agent;
  haul::Flags flags = MakeFlags(&args, &no_agent);
  return haul::RunMain(flags, argc, argv, [&](const haul::StopSignal& stop) -> haul::Outcome {
    for (const std::string& text : no_agent) {
      uint32_t id = 0;
      const std::string error = ReadRobotId(text, &id);
      if (!error.empty()) throw haul::UsageError("--no-agent: " + error);
      args.no_agent.insert(id);
    }
    const haul::TeamConfig config = haul::LoadTeamConfig(args.config);
    try {
      return Run(args, config, stop);
    } catch (const haul::dds::DdsError& e) {
      return {haul::kExitRuntime, std::string("DDS: ") + e.what()};
    }
  });
}
