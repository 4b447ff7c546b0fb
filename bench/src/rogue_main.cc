// haul-drill-rogue: a rogue RobotCommand writer for the bad-commands drill. Publishes, for one
// robot, commands an agent must refuse, in turn: a NaN twist, a twist 10x out of range, and a
// valid-looking twist that expired a second ago; through haul's own Publisher on the default
// command topic (the code that names the topic is the Publisher's: one place to adapt).
//
//   haul-drill-rogue --config TEAM.yaml --robot ID [--rate-hz 30] [--duration-s 5] [--report FILE]
//
// Waits (up to 3 s) until a command reader of the robot's topic has matched, so what it counts as
// sent could reach an agent; prints "haul-drill-rogue: sent N NaN, M out-of-range, K expired ..."
// at exit, and writes the same counts as JSON to --report FILE (what haul-drill reads).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "haul/common/bounds.h"
#include "haul/common/clock.h"
#include "haul/common/flags.h"
#include "haul/common/json_writer.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"

namespace {

struct RogueArgs {
  std::string config;
  int robot_id = 0;
  double rate_hz = 30.0;
  double duration_s = 5.0;
  std::string report;  // JSON counts at exit, for haul-drill
};

haul::Flags RogueFlags(RogueArgs* a) {
  haul::Flags flags("haul-drill-rogue", "--config TEAM.yaml --robot ID [--rate-hz HZ] [--duration-s S] [--report FILE]");
  flags.Text("--config", "FILE", &a->config, "team file").Require()
      .Integer("--robot", "ID", &a->robot_id, haul::bounds::kRobotId, "the robot to send to").Require()
      .Number("--rate-hz", "HZ", &a->rate_hz, haul::bounds::kCommandRateHz,
              "commands per second (default 30)")
      .Number("--duration-s", "S", &a->duration_s, haul::bounds::kDurationS,
              "how long to send (default 5)")
      .Text("--report", "FILE", &a->report,
            "at exit, write {\"robot\", \"nan\", \"out_of_range\", \"expired\"}: the commands "
            "sent, as JSON")
      .Footer("\nA rogue RobotCommand writer (bad-commands drill).\n"
              "exit: 0 done or stopped by a signal, 1 DDS failure, 2 usage or team file\n");
  return flags;
}

// Command k of the rotation: a NaN twist, a twist 10x out of range, or one expired a second ago.
haul::msg::RobotCommand RogueCommand(const haul::RobotConfig& robot, uint64_t k, int64_t now) {
  haul::msg::RobotCommand c;
  c.robot_id = robot.id;
  c.sequence_number = static_cast<uint64_t>(now / 1000) + 1000000000000ull;  // above any planner's
  c.created_at_ns = now;
  c.expires_ns = now + 100000000;
  c.mode = haul::msg::RobotMode::kDrive;
  const int kind = static_cast<int>(k % 3);
  if (kind == 0) {
    c.twist = {std::numeric_limits<double>::quiet_NaN(), 0.0};
  } else if (kind == 1) {
    c.twist = {10.0 * robot.max_linear_mps, 0.0};
  } else {
    c.twist = {0.5 * robot.max_linear_mps, 0.0};
    c.created_at_ns = now - 1100000000;  // well formed, but it expired a second ago
    c.expires_ns = now - 1000000000;
  }
  return c;
}

// Sends the rotation at the rate for the duration (or until a stop signal); counts per kind.
void SendRogue(const RogueArgs& a, const haul::RobotConfig& robot,
               haul::msg::Publisher<haul::msg::RobotCommand>& commands,
               const haul::StopSignal& stop, uint64_t sent[3]) {
  const haul::WallClock wall;
  const auto period = std::chrono::duration<double>(1.0 / a.rate_hz);
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  for (uint64_t k = 0; !stop.Requested(); ++k) {
    if (std::chrono::steady_clock::now() - start > std::chrono::duration<double>(a.duration_s)) {
      break;
    }
    if (commands.Publish(RogueCommand(robot, k, wall.NowNs()))) ++sent[k % 3];
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
}

// The counts as data, for haul-drill (the line above is for people).
void WriteReport(const RogueArgs& a, const uint64_t sent[3]) {
  std::FILE* f = std::fopen(a.report.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("--report: cannot write '" + a.report + "'");
  haul::JsonWriter w;
  w.BeginObject().Key("robot").Integer(a.robot_id);
  w.Key("nan").Integer(static_cast<long long>(sent[0]));
  w.Key("out_of_range").Integer(static_cast<long long>(sent[1]));
  w.Key("expired").Integer(static_cast<long long>(sent[2])).EndObject();
  std::fprintf(f, "%s\n", w.str().c_str());
  if (std::fclose(f) != 0) throw std::runtime_error("--report: cannot write '" + a.report + "'");
}

haul::Outcome RunRogue(const RogueArgs& a, const haul::StopSignal& stop) {
  const haul::TeamConfig team = haul::LoadTeamConfig(a.config);
  const haul::RobotConfig* robot = team.FindRobot(static_cast<uint32_t>(a.robot_id));
  if (robot == nullptr) {
    throw haul::UsageError("--robot: no robot " + std::to_string(a.robot_id) + " in " + a.config);
  }
  haul::dds::ParticipantOptions po;
  po.domain_id = team.dds.domain_id;
  po.profiles_file = team.dds.profiles_file;
  po.participant_profile = team.dds.participant_profile;  // discovers as the team does
  po.name = "haul-drill-rogue";
  haul::dds::Participant participant(po);
  // The robot's own command topic: the only one its agent reads.
  haul::msg::Publisher<haul::msg::RobotCommand> commands(
      participant, haul::msg::TopicOptions(haul::msg::RobotCommandTopic(robot->id)));
  const auto wait_until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (!stop.Requested() && commands.MatchedReaders() < 1 &&
         std::chrono::steady_clock::now() < wait_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("haul-drill-rogue: robot %d, %d command readers matched, %g Hz for %g s\n",
              a.robot_id, commands.MatchedReaders(), a.rate_hz, a.duration_s);
  std::fflush(stdout);
  uint64_t sent[3] = {0, 0, 0};
  SendRogue(a, *robot, commands, stop, sent);
  std::printf("haul-drill-rogue: sent %llu NaN, %llu out-of-range, %llu expired commands for "
              "robot %d\n",
              static_cast<unsigned long long>(sent[0]), static_cast<unsigned long long>(sent[1]),
              static_cast<unsigned long long>(sent[2]), a.robot_id);
  if (!a.report.empty()) WriteReport(a, sent);
  return haul::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  RogueArgs args;
  haul::Flags flags = RogueFlags(&args);
  return haul::RunMain(flags, argc, argv,
                       [&args](const haul::StopSignal& stop) { return RunRogue(args, stop); });
}
