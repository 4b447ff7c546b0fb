// haul-security-probe: one DDS participant of a team, as any role, for the security tests: it
// tries to publish on a topic, or listens to one, and says what happened.
//
//   haul-security-probe send|listen --config TEAM --role ROLE --topic TOPIC [options]
//     TOPIC: command:ID (haul/robot/ID/command), status:ID (haul/robot/ID/status) or mocap
//     --security-dir DIR  this folder instead of the team file's dds.security.dir
//     --no-security       a participant without DDS Security (no certificate at all)
//     --no-file-checks    skip haul's checks of the security files, as an attacker would
//     --seconds S         how long to send or listen (default 3)
//     --frame-base N      send: mocap frame numbers N, N+1, ... (default 0)
//
// send publishes at 50 Hz: drive commands (0.2 m/s, fresh, robot_id ID), statuses (robot_id ID)
// or mocap frames (every body of the team file, at (9, 9) m). Prints one result line:
//   probe: sent N on TOPIC, matched readers at most M         exit 0
//   probe: writer refused: WHY                                exit 3
//   probe: participant refused: WHY                           exit 4
// listen prints "probe: matched writers N at WALL_NS" whenever discovery changes that number,
// then "probe: received N on TOPIC" and, for mocap, one "probe: received block B: N" line per
// block of a million frame numbers seen (senders use different --frame-base), exit 0.
// Exit 2 on bad arguments or a bad team file.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/bounds.h"
#include "haul/common/clock.h"
#include "haul/common/flags.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"

namespace {

struct Args {
  std::string mode, config, role, topic, security_dir;
  std::string kind;  // of --topic: command, status or mocap
  uint32_t id = 0;   // of --topic command:ID or status:ID
  bool no_security = false;
  bool no_file_checks = false;
  double seconds = 3.0;
  int frame_base = 0;
};

constexpr haul::Bound kFrameBase{0, 2e9, ""};

// --topic: "command:3" (kind command, id 3), "status:3" or "mocap"; listen reads mocap only.
haul::Flags::Reader Topic(Args* a) {
  return [a](const std::string& value) {
    const size_t colon = value.find(':');
    const std::string kind = value.substr(0, colon);
    long long id = 0;
    std::string error;
    const bool good =
        colon == std::string::npos
            ? kind == "mocap"
            : (kind == "command" || kind == "status") &&
                  haul::ParseWhole(value.substr(colon + 1), haul::bounds::kRobotId, &id, &error);
    if (a->mode == "listen" && value != "mocap") {
      return "expected mocap (listen reads mocap only), got '" + value + "'";
    }
    if (!good) {
      return "expected command:ID, status:ID or mocap (ID a whole number in " +
             haul::DescribeBound(haul::bounds::kRobotId) + "), got '" + value + "'";
    }
    a->topic = value;
    a->kind = kind;
    a->id = static_cast<uint32_t>(id);
    return std::string();
  };
}

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags(
      "haul-security-probe",
      "send|listen --config TEAM --role ROLE --topic command:ID|status:ID|mocap\n"
      "                           [--security-dir DIR] [--no-security] [--no-file-checks]\n"
      "                           [--seconds S] [--frame-base N]");
  flags.Text("--config", "TEAM", &a->config, "team file")
      .Require()
      .Text("--role", "ROLE", &a->role, "the role whose identity and permissions to use")
      .Custom("--topic", "TOPIC", Topic(a),
              "command:ID (haul/robot/ID/command), status:ID (haul/robot/ID/status) or mocap")
      .Require()
      .Text("--security-dir", "DIR", &a->security_dir,
            "this folder instead of the team file's dds.security.dir")
      .Switch("--no-security", &a->no_security,
              "a participant without DDS Security (no certificate at all)")
      .Switch("--no-file-checks", &a->no_file_checks,
              "skip haul's checks of the security files, as an attacker would")
      .Number("--seconds", "S", &a->seconds, haul::bounds::kDurationS,
              "how long to send or listen (default 3)")
      .Integer("--frame-base", "N", &a->frame_base, kFrameBase,
               "send: mocap frame numbers N, N+1, ... (default 0)")
      .Footer(
          "send publishes at 50 Hz and prints one line:\n"
          "  probe: sent N on TOPIC, matched readers at most M   exit 0\n"
          "  probe: writer refused: WHY                          exit 3\n"
          "  probe: participant refused: WHY                     exit 4\n"
          "listen prints \"probe: matched writers N at WALL_NS\" whenever that number changes,\n"
          "then \"probe: received N on mocap\" and one \"probe: received block B: N\" line per\n"
          "block of a million frame numbers, exit 0.\n"
          "exit 2 on bad arguments or a bad team file, 1 on other failures\n");
  return flags;
}

class Probe {
 public:
  Probe(const Args& args, const haul::TeamConfig& team, const haul::StopSignal& stop)
      : args_(args), team_(team), stop_(stop) {}

  int Send(haul::dds::Participant& p) {
    const uint32_t id = args_.id;
    std::unique_ptr<haul::msg::Publisher<haul::msg::RobotCommand>> commands;
    std::unique_ptr<haul::msg::Publisher<haul::msg::RobotStatus>> statuses;
    std::unique_ptr<haul::msg::Publisher<haul::msg::MocapFrame>> frames;
    try {
      if (args_.kind == "command") {
        commands = std::make_unique<haul::msg::Publisher<haul::msg::RobotCommand>>(
            p, haul::msg::RobotCommandTopic(id));
      } else if (args_.kind == "status") {
        statuses = std::make_unique<haul::msg::Publisher<haul::msg::RobotStatus>>(
            p, haul::msg::RobotStatusTopic(id));
      } else {
        frames = std::make_unique<haul::msg::Publisher<haul::msg::MocapFrame>>(p);
      }
    } catch (const haul::dds::DdsError& e) {
      std::printf("probe: writer refused: %s\n", e.what());
      return 3;
    }
    int sent = 0, matched = 0;
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(args_.seconds);
    for (uint64_t k = 0; !stop_.Requested() && std::chrono::steady_clock::now() < end; ++k) {
      if (commands) {
        commands->Publish(Command(id, k));
        matched = std::max(matched, commands->MatchedReaders());
      } else if (statuses) {
        statuses->Publish(Status(id));
        matched = std::max(matched, statuses->MatchedReaders());
      } else {
        frames->Publish(Frame(static_cast<uint64_t>(args_.frame_base) + k));
        matched = std::max(matched, frames->MatchedReaders());
      }
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::printf("probe: sent %d on %s, matched readers at most %d\n", sent, args_.topic.c_str(),
                matched);
    return 0;
  }

  int Listen(haul::dds::Participant& p) {
    std::mutex mutex;
    std::map<uint64_t, int> blocks;
    int received = 0;
    haul::dds::ReaderEvents events;
    events.on_matched = [this](int writers) {
      std::printf("probe: matched writers %d at %lld\n", writers,
                  static_cast<long long>(wall_.NowNs()));
      std::fflush(stdout);
    };
    haul::msg::Subscriber<haul::msg::MocapFrame> frames(
        p,
        [&](const haul::msg::MocapFrame& f) {
          std::lock_guard<std::mutex> lock(mutex);
          ++received;
          ++blocks[f.frame_number / 1000000];
        },
        {}, events);
    std::printf("probe: listening on %s\n", haul::msg::kMocapFrameTopic);
    std::fflush(stdout);
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(args_.seconds);
    while (!stop_.Requested() && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::lock_guard<std::mutex> lock(mutex);
    std::printf("probe: received %d on mocap\n", received);
    for (const auto& [block, n] : blocks)
      std::printf("probe: received block %llu: %d\n", static_cast<unsigned long long>(block), n);
    return 0;
  }

 private:
  haul::msg::RobotCommand Command(uint32_t id, uint64_t k) const {
    haul::msg::RobotCommand c;
    c.robot_id = id;
    c.sequence_number = 1000000 + k;  // newer than any the real planner sent
    c.created_at_ns = wall_.NowNs();
    c.expires_ns = c.created_at_ns + 200000000;
    c.mode = haul::msg::RobotMode::kDrive;
    c.twist = {0.2, 0.0};
    return c;
  }
  haul::msg::RobotStatus Status(uint32_t id) const {
    haul::msg::RobotStatus s;
    s.robot_id = id;
    s.created_at_ns = wall_.NowNs();
    s.state = haul::msg::AgentState::kIdle;
    return s;
  }
  haul::msg::MocapFrame Frame(uint64_t number) const {
    haul::msg::MocapFrame f;
    f.frame_number = number;
    f.capture_time_ns = f.received_time_ns = wall_.NowNs();
    int32_t body_id = 1;
    f.bodies.push_back({body_id++, team_.payload_mocap_body, 9, 9, 0, 0, 0, 0, 1, 0, true});
    for (const haul::RobotConfig& r : team_.robots) {
      f.bodies.push_back({body_id++, r.mocap_body, 9, 9, 0, 0, 0, 0, 1, 0, true});
    }
    return f;
  }

  const Args& args_;
  const haul::TeamConfig& team_;
  const haul::StopSignal& stop_;
  haul::WallClock wall_;
};

// One participant of `team` as the role asked for, then send or listen.
haul::Outcome Run(const Args& args, const haul::TeamConfig& team, const haul::StopSignal& stop) {
  haul::dds::ParticipantOptions options =
      haul::ParticipantOptionsFor(team, args.role, "haul-security-probe " + args.role);
  if (!args.security_dir.empty()) options.security.dir = args.security_dir;
  if (args.no_security) options.security.enabled = false;
  if (args.no_file_checks) options.security.check_files = false;
  Probe probe(args, team, stop);
  std::unique_ptr<haul::dds::Participant> participant;
  try {
    participant = std::make_unique<haul::dds::Participant>(options);
  } catch (const haul::dds::DdsError& e) {
    std::printf("probe: participant refused: %s\n", e.what());
    return 4;
  }
  return args.mode == "send" ? probe.Send(*participant) : probe.Listen(*participant);
}

}  // namespace

int main(int argc, char** argv) {
  // The mode is the first argument; the table reads the flags after it.
  Args args;
  args.mode = argc > 1 ? argv[1] : "";
  const bool mode_first = args.mode == "send" || args.mode == "listen";
  haul::Flags flags = MakeFlags(&args);
  std::vector<std::string> stray;  // without the mode first: what the table cannot place
  if (!mode_first) flags.Operands("send|listen", &stray);
  const int skip = mode_first ? 1 : 0;
  auto body = [&](const haul::StopSignal& stop) -> haul::Outcome {
    if (!mode_first) {
      throw haul::UsageError("the first argument: expected send or listen, got '" + args.mode +
                             "'");
    }
    const haul::TeamConfig team = haul::LoadTeamConfig(args.config);
    return Run(args, team, stop);
  };
  return haul::RunMain(flags, argc - skip, argv + skip, body);
}
