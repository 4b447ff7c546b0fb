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

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/common/stats.h"
#include "haul/common/team_config.h"
#include "haul/idl/topics.h"
#include "haul/sim/odrive_axis_sim.h"

namespace {

namespace od = haul::can::odrive;
constexpr double kTwoPi = 6.283185307179586;

struct Args {
  std::string config, can;
  int robot = 0;
  int pid = 0;
  double seconds = 10.0;
  double rate_hz = 50.0;
};

constexpr haul::Bound kPid{1.0, 4194304.0, ""};  // Linux's PID_MAX_LIMIT

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-agent-bench",
                    "--config FILE --robot ID --can BUS --agent-pid PID [--seconds S] "
                    "[--rate-hz HZ]");
  flags.Text("--config", "FILE", &a->config, "team file the agent runs with")
      .Require()
      .Integer("--robot", "ID", &a->robot, haul::bounds::kRobotId, "the agent's robot id")
      .Require()
      .Text("--can", "BUS", &a->can, "the agent's CAN bus (its --can)")
      .Require()
      .Integer("--agent-pid", "PID", &a->pid, kPid, "the running haul-agent, for CPU and memory")
      .Require()
      .Number("--seconds", "S", &a->seconds, haul::bounds::kDurationS,
              "measured time, after 1 s of warm-up (default 10)")
      .Number("--rate-hz", "HZ", &a->rate_hz, haul::bounds::kCommandRateHz,
              "command rate (default 50)")
      .Footer("exit: 0 figures printed, 1 could not measure, 2 bad arguments or team file\n");
  return flags;
}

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

// Publish time of each command by the left motor speed it asks for, and the latencies of the
// ones whose Set_Input_Vel arrived; filled by the peer's thread.
class Latencies {
 public:
  explicit Latencies(uint32_t left_node) : left_(left_node) {}

  void Sent(float motor_rev_s, int64_t t_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_[motor_rev_s] = t_ns;
  }
  void OnFrame(int64_t t_ns, const haul::can::CanFrame& f) {
    const auto v = od::DecodeSetInputVel(f);
    if (!v || od::NodeOf(f.id) != left_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = pending_.find(v->vel_rev_s);
    if (it == pending_.end()) return;
    ms_.push_back(static_cast<double>(t_ns - it->second) * 1e-6);
    pending_.erase(it);
  }
  void Clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    ms_.clear();
  }
  std::vector<double> Ms() {
    std::lock_guard<std::mutex> lock(mutex_);
    return ms_;
  }

 private:
  const uint32_t left_;
  std::mutex mutex_;
  std::map<float, int64_t> pending_;
  std::vector<double> ms_;
};

// What the measured part of the run took.
struct Played {
  int commands = 0;
  double cpu_s = 0.0;
  double wall_s = 0.0;
};

bool AgentReady(const haul::msg::Publisher<haul::msg::RobotCommand>& commands,
                const od::AxisSimPeer& peer) {
  return commands.MatchedReaders() >= 1 && peer.axis_state(0) == od::AxisState::kClosedLoopControl;
}

// The planner's part: a command every period, 1 s of warm-up (not measured) then args.seconds.
Played PlayCommands(const Args& args, const haul::RobotConfig& robot,
                    haul::msg::Publisher<haul::msg::RobotCommand>* commands, Latencies* latencies) {
  haul::MonotonicClock mono;
  haul::WallClock wall;
  const int64_t period_ns = static_cast<int64_t>(1e9 / args.rate_hz);
  Played played;
  played.commands = static_cast<int>(args.seconds * args.rate_hz);
  const int warmup = static_cast<int>(args.rate_hz);  // 1 s, not measured
  int64_t t0 = 0;
  uint64_t sequence = 0;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < warmup + played.commands; ++i) {
    if (i == warmup) {
      played.cpu_s = -CpuSeconds(args.pid);
      t0 = mono.NowNs();
      latencies->Clear();
    }
    // A triangle wave in steps so small (0.003 rad/s at the wheel) that the acceleration limit
    // lets each through even when the agent stepped just before.
    const int k = i % 100;
    const double v = 0.05 + 0.0001 * (k < 50 ? k : 100 - k);
    const float motor = static_cast<float>(v / robot.wheel_radius_m * robot.gear_ratio *
                                           robot.left_direction / kTwoPi);
    haul::msg::RobotCommand c;
    c.robot_id = robot.id;
    c.sequence_number = ++sequence;
    c.created_at_ns = wall.NowNs();
    c.expires_ns = c.created_at_ns + 500000000;
    c.mode = haul::msg::RobotMode::kDrive;
    c.twist = {v, 0.0};
    latencies->Sent(motor, mono.NowNs());
    commands->Publish(c);
    next += std::chrono::nanoseconds(period_ns);
    std::this_thread::sleep_until(next);
  }
  played.cpu_s += CpuSeconds(args.pid);
  played.wall_s = static_cast<double>(mono.NowNs() - t0) * 1e-9;
  return played;
}

void PrintFigures(const Args& args, const Played& played, const std::vector<double>& ms) {
  std::printf("haul-agent-bench: %d commands at %.0f Hz over %.1f s on %s\n", played.commands,
              args.rate_hz, played.wall_s, args.can.c_str());
  std::printf(
      "  command published -> Set_Input_Vel on the bus: median %.3f ms, p99 %.3f ms, "
      "max %.3f ms (%zu of %d matched)\n",
      haul::Quantile(ms, 0.5), haul::Quantile(ms, 0.99), haul::Quantile(ms, 1.0), ms.size(),
      played.commands);
  std::printf("  agent CPU: %.2f %% of one core\n", 100.0 * played.cpu_s / played.wall_s);
  std::printf("  agent memory: VmRSS %.1f MB, VmHWM (peak) %.1f MB\n", StatusMb(args.pid, "VmRSS"),
              StatusMb(args.pid, "VmHWM"));
}

haul::Outcome Run(const Args& args) {
  const haul::TeamConfig team = haul::LoadTeamConfig(args.config);
  const haul::RobotConfig* robot = team.FindRobot(static_cast<uint32_t>(args.robot));
  if (robot == nullptr) {
    return {1, "no robot " + std::to_string(args.robot) + " in " + args.config};
  }
  haul::MonotonicClock mono;
  Latencies latencies(robot->can.left_node_id);
  auto bus = haul::can::OpenCanBus(args.can);
  od::AxisSimOptions l, r;
  l.node_id = robot->can.left_node_id;
  r.node_id = robot->can.right_node_id;
  od::AxisSimPeer peer(*bus, mono, {l, r}, [&latencies](int64_t t, const haul::can::CanFrame& f) {
    latencies.OnFrame(t, f);
  });

  haul::dds::Participant participant(
      haul::ParticipantOptionsFor(team, haul::dds::kPlannerRole, "haul-agent-bench"));
  haul::msg::Publisher<haul::msg::RobotCommand> commands(
      participant, haul::msg::TopicOptions{haul::msg::RobotCommandTopic(robot->id)});
  const int64_t ready_by = mono.NowNs() + 15000000000LL;
  while (!AgentReady(commands, peer) && mono.NowNs() < ready_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!AgentReady(commands, peer)) return {1, "agent not ready within 15 s"};
  const Played played = PlayCommands(args, *robot, &commands, &latencies);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::vector<double> ms = latencies.Ms();
  PrintFigures(args, played, ms);
  return ms.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal&) { return Run(args); });
}
