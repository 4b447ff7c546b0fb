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
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct Args {
  std::string mode, config, role, topic, security_dir;
  bool no_security = false;
  bool no_file_checks = false;
  double seconds = 3.0;
  uint64_t frame_base = 0;
};

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "haul-security-probe: %s\nusage: haul-security-probe send|listen --config TEAM "
               "--role ROLE --topic command:ID|status:ID|mocap [--security-dir DIR] "
               "[--no-security] [--no-file-checks] [--seconds S] [--frame-base N]\n",
               error.c_str());
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  if (argc < 2) Usage("send or listen?");
  Args a;
  a.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--no-security") {
      a.no_security = true;
      continue;
    }
    if (flag == "--no-file-checks") {
      a.no_file_checks = true;
      continue;
    }
    if (i + 1 >= argc) Usage(flag + ": missing value");
    const std::string value = argv[++i];
    if (flag == "--config") {
      a.config = value;
    } else if (flag == "--role") {
      a.role = value;
    } else if (flag == "--topic") {
      a.topic = value;
    } else if (flag == "--security-dir") {
      a.security_dir = value;
    } else if (flag == "--seconds") {
      a.seconds = std::atof(value.c_str());
    } else if (flag == "--frame-base") {
      a.frame_base = std::strtoull(value.c_str(), nullptr, 10);
    } else {
      Usage("unknown flag '" + flag + "'");
    }
  }
  if (a.mode != "send" && a.mode != "listen") Usage("the mode is send or listen");
  if (a.config.empty() || a.topic.empty()) Usage("--config and --topic are required");
  if (!(a.seconds > 0)) Usage("--seconds: expected a positive number");
  return a;
}

// "command:3" -> ("command", 3); "mocap" -> ("mocap", 0).
std::pair<std::string, uint32_t> SplitTopic(const std::string& t) {
  const size_t colon = t.find(':');
  if (colon == std::string::npos) return {t, 0};
  return {t.substr(0, colon), static_cast<uint32_t>(std::atoi(t.c_str() + colon + 1))};
}

class Probe {
 public:
  Probe(const Args& args, const haul::TeamConfig& team) : args_(args), team_(team) {}

  int Send(haul::dds::Participant& p) {
    const auto [kind, id] = SplitTopic(args_.topic);
    std::unique_ptr<haul::msg::Publisher<haul::msg::RobotCommand>> commands;
    std::unique_ptr<haul::msg::Publisher<haul::msg::RobotStatus>> statuses;
    std::unique_ptr<haul::msg::Publisher<haul::msg::MocapFrame>> frames;
    try {
      if (kind == "command") {
        commands = std::make_unique<haul::msg::Publisher<haul::msg::RobotCommand>>(
            p, haul::msg::RobotCommandTopic(id));
      } else if (kind == "status") {
        statuses = std::make_unique<haul::msg::Publisher<haul::msg::RobotStatus>>(
            p, haul::msg::RobotStatusTopic(id));
      } else if (kind == "mocap") {
        frames = std::make_unique<haul::msg::Publisher<haul::msg::MocapFrame>>(p);
      } else {
        Usage("--topic: expected command:ID, status:ID or mocap, got '" + args_.topic + "'");
      }
    } catch (const haul::dds::DdsError& e) {
      std::printf("probe: writer refused: %s\n", e.what());
      return 3;
    }
    int sent = 0, matched = 0;
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(args_.seconds);
    for (uint64_t k = 0; g_stop == 0 && std::chrono::steady_clock::now() < end; ++k) {
      if (commands) {
        commands->Publish(Command(id, k));
        matched = std::max(matched, commands->MatchedReaders());
      } else if (statuses) {
        statuses->Publish(Status(id));
        matched = std::max(matched, statuses->MatchedReaders());
      } else {
        frames->Publish(Frame(args_.frame_base + k));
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
    if (args_.topic != "mocap") Usage("listen: only --topic mocap");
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
    while (g_stop == 0 && std::chrono::steady_clock::now() < end) {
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
  haul::WallClock wall_;
};

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  haul::TeamConfig team;
  try {
    team = haul::LoadTeamConfig(args.config);
  } catch (const haul::ConfigError& e) {
    Usage(e.what());
  }
  haul::dds::ParticipantOptions options =
      haul::ParticipantOptionsFor(team, args.role, "haul-security-probe " + args.role);
  if (!args.security_dir.empty()) options.security.dir = args.security_dir;
  if (args.no_security) options.security.enabled = false;
  if (args.no_file_checks) options.security.check_files = false;
  Probe probe(args, team);
  std::unique_ptr<haul::dds::Participant> participant;
  try {
    participant = std::make_unique<haul::dds::Participant>(options);
  } catch (const haul::dds::DdsError& e) {
    std::printf("probe: participant refused: %s\n", e.what());
    return 4;
  }
  return args.mode == "send" ? probe.Send(*participant) : probe.Listen(*participant);
}
