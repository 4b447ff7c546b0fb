// haul-dds-smoke: two roles that exchange RobotCommand and RobotStatus over Fast DDS.
//
//   haul-dds-smoke --role planner --robots 1,2 --count 5 [--profiles FILE] [--timeout-s 20]
//   haul-dds-smoke --role agent --robot-id 1 --count 5 [--profiles FILE] [--timeout-s 20]
//   (and --domain ID, --participant-profile NAME of the profiles file)
//
// The planner sends `count` commands to each robot (one every 50 ms, sequence 1..count) and
// waits until every robot has echoed the last sequence in its RobotStatus. The agent checks
// each command addressed to it (haul::msg::CheckRobotCommand) and answers with a status.
// Both print one line per message sent and received, and exit 0 on success, 1 on timeout,
// 2 on bad arguments. Used by the cross-process test and by deploy/demo.sh.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/clock.h"
#include "haul/idl/topics.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct Args {
  std::string role;
  std::vector<uint32_t> robots;
  uint32_t robot_id = 0;
  int count = 5;
  double timeout_s = 20.0;
  std::string profiles;
  std::string participant_profile = "haul_participant";
  uint32_t domain_id = 0;
};

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "haul-dds-smoke: %s\n"
               "usage: haul-dds-smoke --role planner --robots ID[,ID...] [options]\n"
               "       haul-dds-smoke --role agent --robot-id ID [options]\n"
               "options: --count N (5)  --timeout-s S (20)  --profiles FILE  --domain ID (0)\n"
               "         --participant-profile NAME (haul_participant)\n",
               error.c_str());
  std::exit(2);
}

long ParseInt(const std::string& flag, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo || v > hi) {
    Usage(flag + ": expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
          ", got '" + text + "'");
  }
  return v;
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") Usage("help");
    if (i + 1 >= argc) Usage(flag + ": missing value");
    const std::string value = argv[++i];
    if (flag == "--role") {
      a.role = value;
    } else if (flag == "--robots") {
      std::stringstream ss(value);
      for (std::string id; std::getline(ss, id, ',');) {
        a.robots.push_back(static_cast<uint32_t>(ParseInt(flag, id, 1, 65535)));
      }
    } else if (flag == "--robot-id") {
      a.robot_id = static_cast<uint32_t>(ParseInt(flag, value, 1, 65535));
    } else if (flag == "--count") {
      a.count = static_cast<int>(ParseInt(flag, value, 1, 100000));
    } else if (flag == "--timeout-s") {
      a.timeout_s = static_cast<double>(ParseInt(flag, value, 1, 3600));
    } else if (flag == "--profiles") {
      a.profiles = value;
    } else if (flag == "--participant-profile") {
      a.participant_profile = value;
    } else if (flag == "--domain") {
      a.domain_id = static_cast<uint32_t>(ParseInt(flag, value, 0, 232));
    } else {
      Usage("unknown flag " + flag);
    }
  }
  if (a.role == "planner" && a.robots.empty()) Usage("--role planner needs --robots");
  if (a.role == "agent" && a.robot_id == 0) Usage("--role agent needs --robot-id");
  if (a.role != "planner" && a.role != "agent") Usage("--role must be planner or agent");
  return a;
}

int RunPlanner(const Args& args, haul::dds::Participant& participant) {
  haul::WallClock wall;
  haul::MonotonicClock mono;
  std::mutex mutex;
  std::map<uint32_t, uint64_t> echoed;  // robot id -> last sequence seen in its status
  haul::msg::TeamCommandPublisher commands(participant, args.robots);
  haul::msg::TeamStatusSubscriber statuses(
      participant, args.robots, [&](const haul::msg::RobotStatus& s) {
        const std::string problem = haul::msg::CheckRobotStatus(s);
        std::lock_guard<std::mutex> lock(mutex);
        if (!problem.empty()) {
          std::printf("planner: rejected status from robot %u: %s\n", s.robot_id, problem.c_str());
        } else {
          std::printf("planner: received status robot %u state %s last_command_sequence %llu\n",
                      s.robot_id, haul::msg::ToString(s.state),
                      static_cast<unsigned long long>(s.last_command_sequence));
          echoed[s.robot_id] = s.last_command_sequence;
        }
        std::fflush(stdout);
      });
  std::printf("planner: command writer QoS: %s\n", commands.QosSummary().c_str());
  const int64_t deadline = mono.NowNs() + static_cast<int64_t>(args.timeout_s * 1e9);
  uint64_t sequence = 0;
  auto all_echoed = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    for (uint32_t id : args.robots) {
      if (echoed[id] < static_cast<uint64_t>(args.count)) return false;
    }
    return true;
  };
  while (!g_stop && mono.NowNs() < deadline && !all_echoed()) {
    // Wait until every agent's reader is matched before the first command; after the last
    // sequence keep re-sending it until every robot has echoed it.
    const bool all_matched = std::all_of(args.robots.begin(), args.robots.end(), [&](uint32_t id) {
      return commands.MatchedReaders(id) > 0;
    });
    if (!all_matched) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    if (sequence < static_cast<uint64_t>(args.count)) ++sequence;
    for (uint32_t id : args.robots) {
      haul::msg::RobotCommand c;
      c.robot_id = id;
      c.sequence_number = sequence;
      c.created_at_ns = wall.NowNs();
      c.expires_ns = c.created_at_ns + 200000000;  // 200 ms
      c.mode = haul::msg::RobotMode::kDrive;
      c.twist = {0.1 * id, 0.01 * static_cast<double>(sequence)};
      commands.Publish(c);
      std::printf("planner: sent command robot %u sequence %llu linear %.2f\n", id,
                  static_cast<unsigned long long>(sequence), c.twist.linear_mps);
    }
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!all_echoed()) {
    std::printf("planner: FAILED: not every robot echoed sequence %d within %.0f s\n", args.count,
                args.timeout_s);
    return 1;
  }
  std::printf("planner: OK: every robot echoed sequence %d\n", args.count);
  return 0;
}

int RunAgent(const Args& args, haul::dds::Participant& participant) {
  haul::WallClock wall;
  haul::MonotonicClock mono;
  haul::msg::Publisher<haul::msg::RobotStatus> status(
      participant, haul::msg::TopicOptions{haul::msg::RobotStatusTopic(args.robot_id)});
  std::atomic<uint64_t> last_sequence{0};
  haul::msg::Subscriber<haul::msg::RobotCommand> commands(
      participant,
      [&](const haul::msg::RobotCommand& c) {
        if (c.robot_id != args.robot_id) return;
        const std::string problem = haul::msg::CheckRobotCommand(c);
        if (!problem.empty()) {
          std::printf("agent %u: rejected command: %s\n", args.robot_id, problem.c_str());
          return;
        }
        std::printf("agent %u: received command sequence %llu mode %s linear %.2f\n", args.robot_id,
                    static_cast<unsigned long long>(c.sequence_number), haul::msg::ToString(c.mode),
                    c.twist.linear_mps);
        std::fflush(stdout);
        if (c.sequence_number > last_sequence) last_sequence = c.sequence_number;
      },
      haul::msg::TopicOptions{haul::msg::RobotCommandTopic(args.robot_id)});
  std::printf("agent %u: command reader QoS: %s\n", args.robot_id, commands.QosSummary().c_str());
  const int64_t deadline = mono.NowNs() + static_cast<int64_t>(args.timeout_s * 1e9);
  uint64_t reported = 0;
  int extra = 0;
  // Report status every 50 ms; stop once the planner has had time to see the last sequence.
  while (!g_stop && mono.NowNs() < deadline && extra < 10) {
    haul::msg::RobotStatus s;
    s.robot_id = args.robot_id;
    s.created_at_ns = wall.NowNs();
    s.state = last_sequence > 0 ? haul::msg::AgentState::kActive : haul::msg::AgentState::kIdle;
    s.last_command_sequence = last_sequence;
    status.Publish(s);
    if (s.last_command_sequence != reported) {
      reported = s.last_command_sequence;
      std::printf("agent %u: sent status last_command_sequence %llu\n", args.robot_id,
                  static_cast<unsigned long long>(reported));
      std::fflush(stdout);
    }
    if (reported >= static_cast<uint64_t>(args.count)) ++extra;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (reported < static_cast<uint64_t>(args.count)) {
    std::printf("agent %u: FAILED: last sequence %llu < %d\n", args.robot_id,
                static_cast<unsigned long long>(reported), args.count);
    return 1;
  }
  std::printf("agent %u: OK\n", args.robot_id);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    haul::dds::ParticipantOptions options;
    options.profiles_file = args.profiles;
    options.participant_profile = args.participant_profile;
    options.domain_id = args.domain_id;
    options.name = "haul-dds-smoke-" + args.role;
    haul::dds::Participant participant(options);
    return args.role == "planner" ? RunPlanner(args, participant) : RunAgent(args, participant);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haul-dds-smoke: %s\n", e.what());
    return 1;
  }
}
