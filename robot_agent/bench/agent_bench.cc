// haul-agent-bench: figures for a running haul-agent at a command rate (default 50 Hz).
//
//   haul-agent-bench --config FILE --robot ID --can BUS --agent-pid PID [--seconds S]
//                    [--rate-hz HZ]
//
// Plays the planner (RobotCommand over DDS, a new linear speed every command) and the robot's
// two ODrive axes on BUS, and prints:
//   - latency from publishing a command to its Set_Input_Vel frame arriving at the axes
//     (DDS delivery + the agent + the bus; an upper bound on the agent's own part, which the
//     agent prints at exit as "command-to-CAN latency"), median, p99 and max;
//   - the agent's CPU use (utime + stime from /proc/PID/stat over the run, % of one core);
//   - its resident memory (VmRSS and the peak VmHWM from /proc/PID/status).
// robot_agent/bench/run_agent_bench.sh starts the agent and runs this. Not a test: it
// prints figures and exits 0, or 1 when it could not measure.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/idl/topics.h"
#include "haul/robot_agent/can_bus.h"
#include "haul/robot_agent/odrive_axis_sim.h"
#include "haul/robot_agent/odrive_can_simple.h"

namespace {

namespace od = haul::can::odrive;
constexpr double kTwoPi = 6.283185307179586;

struct Args {
  std::string config, can;
  uint32_t robot = 0;
  int pid = 0;
  double seconds = 10.0;
  double rate_hz = 50.0;
};

// utime + stime of a process, in seconds.
double CpuSeconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t close = text.rfind(')');
  if (close == std::string::npos) return -1.0;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  for (int i = 3; i <= 13; ++i) rest >> field;  // state .. cmajflt
  long utime = 0, stime = 0;
  rest >> utime >> stime;
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// A "VmRSS:   1234 kB" line of /proc/PID/status, in MB.
double StatusMb(int pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return std::atof(line.c_str() + key.size() + 1) / 1024.0;
  }
  return -1.0;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

int Run(const Args& args) {
  const haul::TeamConfig team = haul::LoadTeamConfig(args.config);
  const haul::RobotConfig* robot = team.FindRobot(args.robot);
  if (robot == nullptr) {
    std::fprintf(stderr, "haul-agent-bench: no robot %u in %s\n", args.robot, args.config.c_str());
    return 1;
  }
  haul::MonotonicClock mono;
  haul::WallClock wall;
  // Publish time of each command by the left motor speed it asks for.
  std::mutex mutex;
  std::map<float, int64_t> pending;
  std::vector<double> latencies_ms;
  const uint32_t left = robot->can.left_node_id;
  auto on_frame = [&](int64_t t, const haul::can::CanFrame& f) {
    const auto v = od::DecodeSetInputVel(f);
    if (!v || od::NodeOf(f.id) != left) return;
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = pending.find(v->vel_rev_s);
    if (it == pending.end()) return;
    latencies_ms.push_back(static_cast<double>(t - it->second) * 1e-6);
    pending.erase(it);
  };
  auto bus = haul::can::OpenCanBus(args.can);
  od::AxisSimOptions l, r;
  l.node_id = left;
  r.node_id = robot->can.right_node_id;
  od::AxisSimPeer peer(*bus, mono, {l, r}, on_frame);

  haul::dds::Participant participant(
      haul::ParticipantOptionsFor(team, haul::dds::kPlannerRole, "haul-agent-bench"));
  haul::msg::Publisher<haul::msg::RobotCommand> commands(
      participant, haul::msg::TopicOptions{haul::msg::RobotCommandTopic(robot->id)});
  const int64_t ready_by = mono.NowNs() + 15000000000LL;
  while (
      (commands.MatchedReaders() < 1 || peer.axis_state(0) != od::AxisState::kClosedLoopControl) &&
      mono.NowNs() < ready_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (commands.MatchedReaders() < 1 || peer.axis_state(0) != od::AxisState::kClosedLoopControl) {
    std::fprintf(stderr, "haul-agent-bench: agent not ready within 15 s\n");
    return 1;
  }
  const int64_t period_ns = static_cast<int64_t>(1e9 / args.rate_hz);
  const int total = static_cast<int>(args.seconds * args.rate_hz);
  const int warmup = static_cast<int>(args.rate_hz);  // 1 s, not measured
  double cpu0 = 0.0;
  int64_t t0 = 0;
  uint64_t sequence = 0;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < warmup + total; ++i) {
    if (i == warmup) {
      cpu0 = CpuSeconds(args.pid);
      t0 = mono.NowNs();
      std::lock_guard<std::mutex> lock(mutex);
      latencies_ms.clear();
    }
    // A triangle wave in steps so small (0.003 rad/s at the wheel) that the acceleration limit
    // lets each through even when the agent stepped just before.
    const int k = i % 100;
    const double v = 0.05 + 0.0001 * (k < 50 ? k : 100 - k);
    const float motor = static_cast<float>(v / robot->wheel_radius_m * robot->gear_ratio *
                                           robot->left_direction / kTwoPi);
    haul::msg::RobotCommand c;
    c.robot_id = robot->id;
    c.sequence_number = ++sequence;
    c.created_at_ns = wall.NowNs();
    c.expires_ns = c.created_at_ns + 500000000;
    c.mode = haul::msg::RobotMode::kDrive;
    c.twist = {v, 0.0};
    {
      std::lock_guard<std::mutex> lock(mutex);
      pending[motor] = mono.NowNs();
    }
    commands.Publish(c);
    next += std::chrono::nanoseconds(period_ns);
    std::this_thread::sleep_until(next);
  }
  const double cpu_s = CpuSeconds(args.pid) - cpu0;
  const double wall_s = static_cast<double>(mono.NowNs() - t0) * 1e-9;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(mutex);
  std::printf("haul-agent-bench: %d commands at %.0f Hz over %.1f s on %s\n", total, args.rate_hz,
              wall_s, args.can.c_str());
  std::printf(
      "  command published -> Set_Input_Vel on the bus: median %.3f ms, p99 %.3f ms, "
      "max %.3f ms (%zu of %d matched)\n",
      Percentile(latencies_ms, 0.5), Percentile(latencies_ms, 0.99), Percentile(latencies_ms, 1.0),
      latencies_ms.size(), total);
  std::printf("  agent CPU: %.2f %% of one core\n", 100.0 * cpu_s / wall_s);
  std::printf("  agent memory: VmRSS %.1f MB, VmHWM (peak) %.1f MB\n", StatusMb(args.pid, "VmRSS"),
              StatusMb(args.pid, "VmHWM"));
  return latencies_ms.empty() ? 1 : 0;
}

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "haul-agent-bench: %s\nusage: haul-agent-bench --config FILE --robot ID --can BUS "
               "--agent-pid PID [--seconds S] [--rate-hz HZ]\n",
               error.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) Usage(flag + ": missing value");
    const std::string value = argv[++i];
    if (flag == "--config") {
      args.config = value;
    } else if (flag == "--can") {
      args.can = value;
    } else if (flag == "--robot") {
      args.robot = static_cast<uint32_t>(std::atoi(value.c_str()));
    } else if (flag == "--agent-pid") {
      args.pid = std::atoi(value.c_str());
    } else if (flag == "--seconds") {
      args.seconds = std::atof(value.c_str());
    } else if (flag == "--rate-hz") {
      args.rate_hz = std::atof(value.c_str());
    } else {
      Usage("unknown flag " + flag);
    }
  }
  if (args.config.empty() || args.can.empty() || args.robot == 0 || args.pid <= 0 ||
      !(args.seconds > 0) || !(args.rate_hz > 0)) {
    Usage("--config, --robot, --can and --agent-pid are required; --seconds, --rate-hz > 0");
  }
  try {
    return Run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haul-agent-bench: %s\n", e.what());
    return 1;
  }
}
