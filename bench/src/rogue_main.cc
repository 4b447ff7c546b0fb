// haul-drill-rogue: a rogue RobotCommand writer for the bad-commands drill. Publishes, for one
// robot, commands an agent must refuse, in turn: a NaN twist, a twist 10x out of range, and a
// valid-looking twist that expired a second ago; through haul's own Publisher on the default
// command topic (the code that names the topic is the Publisher's: one place to adapt).
//
//   haul-drill-rogue --config TEAM.yaml --robot ID [--rate-hz 30] [--duration-s 5]
//
// Waits (up to 3 s) until every agent's command reader has matched, so what it counts as sent
// could reach them; prints "haul-drill-rogue: sent N NaN, M out-of-range, K expired ..." at exit.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <thread>

#include "haul/common/bounds.h"
#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

int Usage(const std::string& why) {
  std::fprintf(stderr,
               "haul-drill-rogue: %s\nusage: haul-drill-rogue --config TEAM.yaml --robot ID "
               "[--rate-hz HZ] [--duration-s S]\n",
               why.c_str());
  return 2;
}

struct RogueArgs {
  std::string config;
  long robot_id = -1;
  double rate_hz = 30.0;
  double duration_s = 5.0;
};

// One flag and its value; an exit status when the command line is done with (help, bad value).
std::optional<int> ParseFlag(const std::string& flag, const std::string& value, RogueArgs* a) {
  std::string error;
  double number = 0.0;
  if (flag == "--config") {
    a->config = value;
  } else if (flag == "--robot") {
    if (!haul::ParseBounded(value, haul::bounds::kRobotId, &number, &error) ||
        number != static_cast<long>(number)) {
      return Usage("--robot: expected a robot id in 1..65535, got '" + value + "'");
    }
    a->robot_id = static_cast<long>(number);
  } else if (flag == "--rate-hz") {
    if (!haul::ParseBounded(value, haul::bounds::kCommandRateHz, &a->rate_hz, &error)) {
      return Usage("--rate-hz: " + error);
    }
  } else if (flag == "--duration-s") {
    if (!haul::ParseBounded(value, haul::bounds::kDurationS, &a->duration_s, &error)) {
      return Usage("--duration-s: " + error);
    }
  } else {
    return Usage("unknown flag '" + flag + "'");
  }
  return std::nullopt;
}

std::optional<int> ParseArgs(int argc, char** argv, RogueArgs* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      Usage("a rogue RobotCommand writer (bad-commands drill)");
      return 0;
    }
    if (i + 1 >= argc) return Usage(flag + " needs a value");
    if (const auto status = ParseFlag(flag, argv[++i], a)) return status;
  }
  if (a->config.empty() || a->robot_id < 1) return Usage("--config and --robot are required");
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  RogueArgs args;
  if (const auto status = ParseArgs(argc, argv, &args)) return *status;
  const std::string& config = args.config;
  const long robot_id = args.robot_id;
  const double rate_hz = args.rate_hz, duration_s = args.duration_s;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    const haul::TeamConfig team = haul::LoadTeamConfig(config);
    const haul::RobotConfig* robot = team.FindRobot(static_cast<uint32_t>(robot_id));
    if (robot == nullptr) return Usage("no robot " + std::to_string(robot_id) + " in " + config);
    haul::dds::ParticipantOptions po;
    po.domain_id = team.dds.domain_id;
    po.profiles_file = team.dds.profiles_file;
    po.name = "haul-drill-rogue";
    haul::dds::Participant participant(po);
    // The robot's own command topic: the only one its agent reads.
    haul::msg::Publisher<haul::msg::RobotCommand> commands(
        participant, haul::msg::TopicOptions(haul::msg::RobotCommandTopic(robot->id)));
    const auto wait_until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (!g_stop && commands.MatchedReaders() < 1 &&
           std::chrono::steady_clock::now() < wait_until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::printf("haul-drill-rogue: robot %ld, %d command readers matched, %g Hz for %g s\n",
                robot_id, commands.MatchedReaders(), rate_hz, duration_s);
    std::fflush(stdout);
    const haul::WallClock wall;
    uint64_t sent[3] = {0, 0, 0};
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    for (uint64_t k = 0; !g_stop; ++k) {
      if (std::chrono::steady_clock::now() - start > std::chrono::duration<double>(duration_s)) {
        break;
      }
      const int64_t now = wall.NowNs();
      haul::msg::RobotCommand c;
      c.robot_id = robot->id;
      c.sequence_number = static_cast<uint64_t>(now / 1000) + 1000000000000ull;  // above any planner's
      c.created_at_ns = now;
      c.expires_ns = now + 100000000;
      c.mode = haul::msg::RobotMode::kDrive;
      const int kind = static_cast<int>(k % 3);
      if (kind == 0) {
        c.twist = {std::numeric_limits<double>::quiet_NaN(), 0.0};
      } else if (kind == 1) {
        c.twist = {10.0 * robot->max_linear_mps, 0.0};
      } else {
        c.twist = {0.5 * robot->max_linear_mps, 0.0};
        c.created_at_ns = now - 1100000000;  // well formed, but it expired a second ago
        c.expires_ns = now - 1000000000;
      }
      if (commands.Publish(c)) ++sent[kind];
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    std::printf("haul-drill-rogue: sent %llu NaN, %llu out-of-range, %llu expired commands for "
                "robot %ld\n",
                static_cast<unsigned long long>(sent[0]), static_cast<unsigned long long>(sent[1]),
                static_cast<unsigned long long>(sent[2]), robot_id);
    return 0;
  } catch (const haul::ConfigError& e) {
    return Usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haul-drill-rogue: %s\n", e.what());
    return 1;
  }
}
