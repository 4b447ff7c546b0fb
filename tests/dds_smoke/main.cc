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
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/bounds.h"
#include "haul/common/clock.h"
#include "haul/common/flags.h"
#include "haul/common/process.h"
#include "haul/idl/topics.h"

namespace {

struct Args {
  std::string role;
  std::vector<uint32_t> robots;
  int robot_id = 0;
  int count = 5;
  int timeout_s = 20;
  std::string profiles;
  std::string participant_profile = "haul_participant";
  int domain_id = 0;
};

constexpr haul::Bound kCount{1, 100000, "commands"};
constexpr haul::Bound kTimeoutS{1, 3600, "s"};

// "1,2": robot ids, each a whole number within haul::bounds::kRobotId.
haul::Flags::Reader RobotIds(std::vector<uint32_t>* out) {
  return [out](const std::string& value) {
    std::stringstream ss(value);
    for (std::string id; std::getline(ss, id, ',');) {
      long long whole = 0;
      std::string error;
      if (!haul::ParseWhole(id, haul::bounds::kRobotId, &whole, &error)) {
        return "expected ID[,ID...] (each a whole number in " +
               haul::DescribeBound(haul::bounds::kRobotId) + "), got '" + value + "'";
      }
      out->push_back(static_cast<uint32_t>(whole));
    }
    return out->empty() ? "expected ID[,ID...], got '" + value + "'" : std::string();
  };
}

// "planner" or "agent".
haul::Flags::Reader Role(std::string* out) {
  return [out](const std::string& value) {
    if (value != "planner" && value != "agent") {
      return "expected planner or agent, got '" + value + "'";
    }
    *out = value;
    return std::string();
  };
}

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-dds-smoke",
                    "--role planner --robots ID[,ID...] [options]\n"
                    "       haul-dds-smoke --role agent --robot-id ID [options]");
  flags
      .Custom("--role", "planner|agent", Role(&a->role),
              "planner: send commands and wait for the echoes; agent: echo them")
      .Require()
      .Custom("--robots", "ID[,ID...]", RobotIds(&a->robots), "planner: the robots to command")
      .Integer("--robot-id", "ID", &a->robot_id, haul::bounds::kRobotId, "agent: this robot's id")
      .Integer("--count", "N", &a->count, kCount, "commands per robot (default 5)")
      .Integer("--timeout-s", "S", &a->timeout_s, kTimeoutS,
               "give up (exit 1) after S whole seconds (default 20)")
      .Text("--profiles", "FILE", &a->profiles, "Fast DDS XML profiles file")
      .Text("--participant-profile", "NAME", &a->participant_profile,
            "participant profile of the profiles file (default haul_participant)")
      .Integer("--domain", "ID", &a->domain_id, haul::bounds::kDomainId, "DDS domain (default 0)")
      .Footer("exit: 0 every message exchanged, 1 timeout or DDS failure, 2 bad arguments\n");
  return flags;
}

// What the table cannot check alone: each role's own flag.
void CheckRole(const Args& a) {
  if (a.role == "planner" && a.robots.empty()) {
    throw haul::UsageError("--role planner needs --robots");
  }
  if (a.role == "agent" && a.robot_id == 0) {
    throw haul::UsageError("--role agent needs --robot-id");
  }
}

// Sends command `sequence` to every robot of `robots` and says so.
void SendCommands(const std::vector<uint32_t>& robots, uint64_t sequence,
                  const haul::WallClock& wall, haul::msg::TeamCommandPublisher* commands) {
  for (uint32_t id : robots) {
    haul::msg::RobotCommand c;
    c.robot_id = id;
    c.sequence_number = sequence;
    c.created_at_ns = wall.NowNs();
    c.expires_ns = c.created_at_ns + 200000000;  // 200 ms
    c.mode = haul::msg::RobotMode::kDrive;
    c.twist = {0.1 * id, 0.01 * static_cast<double>(sequence)};
    commands->Publish(c);
    std::printf("planner: sent command robot %u sequence %llu linear %.2f\n", id,
                static_cast<unsigned long long>(sequence), c.twist.linear_mps);
  }
  std::fflush(stdout);
}

int RunPlanner(const Args& args, haul::dds::Participant& participant,
               const haul::StopSignal& stop) {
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
  while (!stop.Requested() && mono.NowNs() < deadline && !all_echoed()) {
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
    SendCommands(args.robots, sequence, wall, &commands);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!all_echoed()) {
    std::printf("planner: FAILED: not every robot echoed sequence %d within %d s\n", args.count,
                args.timeout_s);
    return 1;
  }
  std::printf("planner: OK: every robot echoed sequence %d\n", args.count);
  return 0;
}

int RunAgent(const Args& args, haul::dds::Participant& participant, const haul::StopSignal& stop) {
  const auto id = static_cast<uint32_t>(args.robot_id);
  haul::WallClock wall;
  haul::MonotonicClock mono;
  haul::msg::Publisher<haul::msg::RobotStatus> status(
      participant, haul::msg::TopicOptions{haul::msg::RobotStatusTopic(id)});
  std::atomic<uint64_t> last_sequence{0};
  haul::msg::Subscriber<haul::msg::RobotCommand> commands(
      participant,
      [&](const haul::msg::RobotCommand& c) {
        if (c.robot_id != id) return;
        const std::string problem = haul::msg::CheckRobotCommand(c);
        if (!problem.empty()) {
          std::printf("agent %u: rejected command: %s\n", id, problem.c_str());
          return;
        }
        std::printf("agent %u: received command sequence %llu mode %s linear %.2f\n", id,
                    static_cast<unsigned long long>(c.sequence_number), haul::msg::ToString(c.mode),
                    c.twist.linear_mps);
        std::fflush(stdout);
        if (c.sequence_number > last_sequence) last_sequence = c.sequence_number;
      },
      haul::msg::TopicOptions{haul::msg::RobotCommandTopic(id)});
  std::printf("agent %u: command reader QoS: %s\n", id, commands.QosSummary().c_str());
  const int64_t deadline = mono.NowNs() + static_cast<int64_t>(args.timeout_s * 1e9);
  uint64_t reported = 0;
  int extra = 0;
  // Report status every 50 ms; stop once the planner has had time to see the last sequence.
  while (!stop.Requested() && mono.NowNs() < deadline && extra < 10) {
    haul::msg::RobotStatus s;
    s.robot_id = id;
    s.created_at_ns = wall.NowNs();
    s.state = last_sequence > 0 ? haul::msg::AgentState::kActive : haul::msg::AgentState::kIdle;
    s.last_command_sequence = last_sequence;
    status.Publish(s);
    if (s.last_command_sequence != reported) {
      reported = s.last_command_sequence;
      std::printf("agent %u: sent status last_command_sequence %llu\n", id,
                  static_cast<unsigned long long>(reported));
      std::fflush(stdout);
    }
    if (reported >= static_cast<uint64_t>(args.count)) ++extra;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (reported < static_cast<uint64_t>(args.count)) {
    std::printf("agent %u: FAILED: last sequence %llu < %d\n", id,
                static_cast<unsigned long long>(reported), args.count);
    return 1;
  }
  std::printf("agent %u: OK\n", id);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) -> haul::Outcome {
    CheckRole(args);
    haul::dds::ParticipantOptions options;
    options.profiles_file = args.profiles;
    options.participant_profile = args.participant_profile;
    options.domain_id = static_cast<uint32_t>(args.domain_id);
    options.name = "haul-dds-smoke-" + args.role;
    haul::dds::Participant participant(options);
    return args.role == "planner" ? RunPlanner(args, participant, stop)
                                  : RunAgent(args, participant, stop);
  });
}
