// haul-agent-check: drives a real haul-agent process over real DDS and a real CAN bus and
// checks what it does, playing the planner (RobotCommand over DDS) and the robot's two ODrive
// axes (heartbeats, encoder estimates, axis states) on the bus.
//
//   haul-agent-check AGENT CONFIG ROBOT_ID BUS AGENT_LOG
//
// It starts the agent itself and runs, in one go: start sequence, twist to wheel frames, NaN
// rejection, watchdog (stale commands), a motor controller that goes silent, and shutdown.
// Prints one "PASS name: detail" or "FAIL name: detail" line per check and exits 0 when every
// check passed, 1 otherwise, 2 on bad arguments. Bounded: the whole run takes about 10 s and
// never more than 60 s.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/idl/topics.h"
#include "haul/sim/odrive_axis_sim.h"

extern char** environ;

namespace {

// The agent's pid, for the SIGALRM bound to take it down too (kill is async-signal-safe).
volatile std::sig_atomic_t g_agent_pid = 0;
void OnAlarm(int) {
  if (g_agent_pid > 0) kill(static_cast<pid_t>(g_agent_pid), SIGKILL);
  _exit(3);
}

namespace od = haul::can::odrive;
constexpr double kTwoPi = 6.283185307179586;
constexpr int64_t kMs = 1000000;

struct Args {
  std::string agent, config, can, log;
  uint32_t robot = 0;
};

struct Seen {
  int64_t t_ns;
  haul::can::CanFrame frame;
};

// The two axes on the bus, with every frame the agent sent recorded.
class Peer {
 public:
  Peer(haul::can::CanBus& bus, const haul::Clock& clock, uint32_t left, uint32_t right)
      : sim_(bus, clock, {Options(left), Options(right)},
             [this](int64_t t, const haul::can::CanFrame& f) {
               std::lock_guard<std::mutex> lock(mutex_);
               seen_.push_back({t, f});
             }) {}

  void SetSilent(int side, bool silent) { sim_.SetSilent(static_cast<size_t>(side), silent); }
  od::AxisState State(int side) { return sim_.axis_state(static_cast<size_t>(side)); }
  std::vector<Seen> Frames() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }

 private:
  static od::AxisSimOptions Options(uint32_t node) {
    od::AxisSimOptions o;
    o.node_id = node;
    return o;
  }

  std::mutex mutex_;
  std::vector<Seen> seen_;
  od::AxisSimPeer sim_;  // last: its thread stops before the record goes
};

class Check {
 public:
  Check(const Args& args, const haul::TeamConfig& team, const haul::RobotConfig& robot,
        const haul::StopSignal& stop)
      : args_(args), team_(team), robot_(robot), stop_(stop) {}

  int Run() {
    auto bus = haul::can::OpenCanBus(args_.can);
    Peer peer(*bus, mono_, robot_.can.left_node_id, robot_.can.right_node_id);
    haul::dds::Participant participant(
        haul::ParticipantOptionsFor(team_, haul::dds::kPlannerRole, "haul-agent-check"));
    participant_ = &participant;
    commands_ = std::make_unique<haul::msg::Publisher<haul::msg::RobotCommand>>(
        participant, haul::msg::TopicOptions{haul::msg::RobotCommandTopic(robot_.id)});
    haul::msg::Subscriber<haul::msg::RobotStatus> statuses(
        participant,
        [this](const haul::msg::RobotStatus& s) {
          if (s.robot_id != robot_.id) return;
          std::lock_guard<std::mutex> lock(status_mutex_);
          status_ = s;
          ++statuses_;
        },
        haul::msg::TopicOptions{haul::msg::RobotStatusTopic(robot_.id)});
    peer_ = &peer;
    if (!SpawnAgent()) return 1;
    CheckStart();
    CheckTwist();
    CheckNanRejected();
    CheckPlannerLost();
    CheckWatchdog();
    CheckSilentController();
    CheckShutdown();
    if (agent_pid_ > 0) {
      kill(agent_pid_, SIGKILL);
      waitpid(agent_pid_, nullptr, 0);
    }
    commands_.reset();
    std::printf("%s: %d checks failed\n", failures_ == 0 ? "PASSED" : "FAILED", failures_);
    return failures_ == 0 ? 0 : 1;
  }

 private:
  void Report(bool ok, const std::string& name, const std::string& detail) {
    std::printf("%s %s: %s\n", ok ? "PASS" : "FAIL", name.c_str(), detail.c_str());
    std::fflush(stdout);
    if (!ok) ++failures_;
  }

  bool SpawnAgent() {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, args_.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const std::string robot = std::to_string(args_.robot);
    std::vector<const char*> argv = {args_.agent.c_str(), "--config",    args_.config.c_str(),
                                     "--robot",           robot.c_str(), "--can",
                                     args_.can.c_str(),   nullptr};
    const int rc = posix_spawn(&agent_pid_, args_.agent.c_str(), &actions, nullptr,
                               const_cast<char* const*>(argv.data()), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc == 0) g_agent_pid = agent_pid_;
    Report(rc == 0, "spawn",
           args_.agent + (rc == 0 ? " started" : ": " + std::string(strerror(rc))));
    return rc == 0;
  }

  // Polls `done` every 5 ms until it holds, `timeout_s` passes or a stop signal comes; meanwhile
  // publishes a command every 20 ms when `twist` is given.
  bool WaitFor(double timeout_s, const std::function<bool()>& done,
               const haul::Twist2* twist = nullptr, double nan_at_s = -1.0) {
    const int64_t end = mono_.NowNs() + static_cast<int64_t>(timeout_s * 1e9);
    int64_t next_command = 0;
    const int64_t start = mono_.NowNs();
    bool nan_sent = false;
    while (mono_.NowNs() < end && !stop_.Requested()) {
      if (done()) return true;
      if (twist != nullptr && mono_.NowNs() >= next_command) {
        haul::Twist2 t = *twist;
        if (nan_at_s >= 0 && !nan_sent && mono_.NowNs() - start >= nan_at_s * 1e9) {
          t.linear_mps = std::numeric_limits<double>::quiet_NaN();
          nan_sent = true;
        }
        Publish(t);
        next_command = mono_.NowNs() + 20 * kMs;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return done();
  }

  void Publish(const haul::Twist2& twist) {
    haul::msg::RobotCommand c;
    c.robot_id = robot_.id;
    c.sequence_number = ++sequence_;
    c.created_at_ns = wall_.NowNs();
    c.expires_ns = c.created_at_ns + 500 * kMs;
    c.mode = haul::msg::RobotMode::kDrive;
    c.twist = twist;
    commands_->Publish(c);
    last_publish_ns_ = mono_.NowNs();
  }

  haul::msg::RobotStatus Status(uint64_t* count = nullptr) {
    std::lock_guard<std::mutex> lock(status_mutex_);
    if (count != nullptr) *count = statuses_;
    return status_;
  }

  uint32_t Node(int side) const {
    return side == 0 ? robot_.can.left_node_id : robot_.can.right_node_id;
  }
  // Set_Input_Vel to the node as wheel rad/s, NaN when none since `since_ns`.
  double LastWheel(int side, int64_t since_ns = 0) {
    const std::vector<Seen> seen = peer_->Frames();
    for (auto it = seen.rbegin(); it != seen.rend() && it->t_ns >= since_ns; ++it) {
      if (od::NodeOf(it->frame.id) != Node(side)) continue;
      if (const auto v = od::DecodeSetInputVel(it->frame)) return ToWheel(side, v->vel_rev_s);
    }
    return std::numeric_limits<double>::quiet_NaN();
  }
  double ToWheel(int side, double motor_rev_s) const {
    const int dir = side == 0 ? robot_.left_direction : robot_.right_direction;
    return motor_rev_s * kTwoPi / robot_.gear_ratio * dir;
  }
  // Time of the first frame since `since_ns` that `match` accepts; -1 when none.
  int64_t FirstFrame(int64_t since_ns,
                     const std::function<bool(const haul::can::CanFrame&)>& match) {
    for (const Seen& s : peer_->Frames()) {
      if (s.t_ns >= since_ns && match(s.frame)) return s.t_ns;
    }
    return -1;
  }
  int64_t FirstZero(int side, int64_t since_ns) {
    return FirstFrame(since_ns, [&](const haul::can::CanFrame& f) {
      const auto v = od::DecodeSetInputVel(f);
      return od::NodeOf(f.id) == Node(side) && v && v->vel_rev_s == 0.0f;
    });
  }

  static std::string Ms(int64_t ns) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.1f ms", static_cast<double>(ns) * 1e-6);
    return text;
  }

  void CheckStart() {
    const bool closed = WaitFor(10.0, [&] {
      return peer_->State(0) == od::AxisState::kClosedLoopControl &&
             peer_->State(1) == od::AxisState::kClosedLoopControl;
    });
    std::string order = "mode then closed loop on both nodes";
    bool ok = closed;
    for (int side : {0, 1}) {
      const int64_t mode = FirstFrame(0, [&](const haul::can::CanFrame& f) {
        return f == od::EncodeSetControllerMode(
                        Node(side), {od::ControlMode::kVelocity, od::InputMode::kVelRamp});
      });
      const int64_t state = FirstFrame(0, [&](const haul::can::CanFrame& f) {
        return f == od::EncodeSetAxisState(Node(side), od::AxisState::kClosedLoopControl);
      });
      if (mode < 0 || state < 0 || mode > state) {
        ok = false;
        order = "node " + std::to_string(Node(side)) + ": Set_Controller_Mode(velocity, ramp) " +
                "then Set_Axis_State(CLOSED_LOOP_CONTROL) missing or out of order";
      }
    }
    const bool idle = WaitFor(3.0, [&] {
      uint64_t n = 0;
      const auto s = Status(&n);
      return n > 0 && s.state == haul::msg::AgentState::kIdle;
    });
    Report(ok && idle, "start",
           order + (idle ? "; status idle"
                         : "; no idle status (state " +
                               std::string(haul::msg::ToString(Status().state)) + ")"));
  }

  void CheckTwist() {
    const haul::Twist2 twist{0.1, 0.5};
    const double half = 0.5 * robot_.wheel_separation_m;
    const double want[2] = {(0.1 - 0.5 * half) / robot_.wheel_radius_m,
                            (0.1 + 0.5 * half) / robot_.wheel_radius_m};
    auto reached = [&] {
      return std::abs(LastWheel(0) - want[0]) < 1e-4 && std::abs(LastWheel(1) - want[1]) < 1e-4 &&
             Status().state == haul::msg::AgentState::kActive;
    };
    const bool ok = WaitFor(2.0, reached, &twist);
    char detail[160];
    std::snprintf(detail, sizeof(detail), "wheels %.4f / %.4f rad/s (want %.4f / %.4f), status %s",
                  LastWheel(0), LastWheel(1), want[0], want[1],
                  haul::msg::ToString(Status().state));
    Report(ok, "twist", detail);
  }

  void CheckNanRejected() {
    const haul::Twist2 twist{0.1, 0.5};
    const double before = LastWheel(0);
    const int64_t start = mono_.NowNs();
    const bool flagged = WaitFor(
        1.0, [&] { return (Status().fault_bits & haul::msg::kFaultBadCommand) != 0; }, &twist, 0.1);
    bool finite = true;
    for (const Seen& s : peer_->Frames()) {
      if (const auto v = od::DecodeSetInputVel(s.frame))
        finite = finite && std::isfinite(v->vel_rev_s);
    }
    const bool steady = std::abs(LastWheel(0, start) - before) < 1e-6;
    Report(flagged && finite && steady, "nan",
           std::string(flagged ? "FAULT_BAD_COMMAND reported" : "no FAULT_BAD_COMMAND") +
               (finite ? ", every Set_Input_Vel finite" : ", a non-finite Set_Input_Vel was sent") +
               (steady ? ", wheels unchanged" : ", wheels changed"));
  }

  // The planner's command writer goes away while commands flow: the agent learns it from the
  // reader's liveliness event and stops at its next step, well before cmd_timeout_s would.
  // Then a new writer (a restarted planner) is obeyed again.
  void CheckPlannerLost() {
    const haul::Twist2 twist{0.1, 0.5};
    WaitFor(
        0.3, [] { return false; }, &twist);
    commands_.reset();
    const int64_t lost = mono_.NowNs();
    WaitFor(1.0, [&] { return FirstZero(0, lost) >= 0; });
    const int64_t zero = FirstZero(0, lost);
    // Well below cmd_timeout_s, so the stale path cannot pass for the liveliness one.
    const double bound_s = (slack_s_ > 0.1 ? 0.8 : 0.5) * robot_.cmd_timeout_s;
    const bool stopped = zero >= 0 && zero - lost <= static_cast<int64_t>(bound_s * 1e9);
    commands_ = std::make_unique<haul::msg::Publisher<haul::msg::RobotCommand>>(
        *participant_, haul::msg::TopicOptions{haul::msg::RobotCommandTopic(robot_.id)});
    const bool back = WaitFor(
        3.0, [&] { return Status().state == haul::msg::AgentState::kActive; }, &twist);
    Report(stopped && back, "planner-lost",
           "command writer deleted: first zero-speed frame " +
               (zero >= 0 ? Ms(zero - lost) : "never") + " later (stale would take " +
               Ms(static_cast<int64_t>(robot_.cmd_timeout_s * 1e9)) + ", bound " +
               Ms(static_cast<int64_t>(bound_s * 1e9)) + "); " +
               (back ? "a new writer is obeyed" : "a new writer is not obeyed"));
  }

  // The watchdog runs on the agent's side from the moment the last command arrived; DDS
  // delivery before that is not the agent's. So the last command carries a twist of its own,
  // and the first frame with it marks when the agent had it.
  void CheckWatchdog() {
    const haul::Twist2 twist{0.1, 0.5};
    WaitFor(
        0.3, [] { return false; }, &twist);  // steady before the stop
    const haul::Twist2 last{0.1, 0.52};
    Publish(last);
    const int64_t published = last_publish_ns_;
    const double want_left =
        (last.linear_mps - last.angular_radps * 0.5 * robot_.wheel_separation_m) /
        robot_.wheel_radius_m;
    const double budget_s =
        robot_.cmd_timeout_s + 1.0 / robot_.agent.control_rate_hz + robot_.agent.stop_ramp_s;
    WaitFor(budget_s + 1.0,
            [&] { return FirstZero(0, published) >= 0 && FirstZero(1, published) >= 0; });
    const int64_t acted = FirstFrame(published, [&](const haul::can::CanFrame& f) {
      const auto v = od::DecodeSetInputVel(f);
      return od::NodeOf(f.id) == Node(0) && v &&
             std::abs(ToWheel(0, v->vel_rev_s) - want_left) < 1e-4;
    });
    const int64_t zero = std::max(FirstZero(0, published), FirstZero(1, published));
    const bool seen = acted >= 0 && FirstZero(0, published) >= 0 && FirstZero(1, published) >= 0;
    const bool ok = seen && zero - acted <= static_cast<int64_t>((budget_s + slack_s_) * 1e9);
    Report(ok, "watchdog",
           "first zero-speed frame on both wheels " + (seen ? Ms(zero - acted) : "never") +
               " after the agent acted on the last command (" +
               (acted >= 0 ? Ms(acted - published) : "never") +
               " after it was published; cmd_timeout_s + one period + stop_ramp_s = " +
               Ms(static_cast<int64_t>(budget_s * 1e9)) + ", slack " + Ms(slack_s_ * 1e9) + ")");
    // The status that says so follows over DDS.
    const bool stale =
        WaitFor(0.5, [&] { return (Status().fault_bits & haul::msg::kFaultCommandStale) != 0; });
    Report(stale, "watchdog-status", stale ? "FAULT_COMMAND_STALE reported" : "not reported");
  }

  void CheckSilentController() {
    const haul::Twist2 twist{0.1, 0.0};
    WaitFor(
        1.0, [&] { return Status().state == haul::msg::AgentState::kActive && LastWheel(1) > 0.1; },
        &twist);
    peer_->SetSilent(0, true);
    const int64_t silent = mono_.NowNs();
    auto faulted = [&] {
      return FirstFrame(silent,
                        [&](const haul::can::CanFrame& f) {
                          return f == od::EncodeEstop(Node(0));
                        }) >= 0 &&
             FirstZero(1, silent) >= 0 &&
             (Status().fault_bits & haul::msg::kFaultLeftSilent) != 0 &&
             Status().state == haul::msg::AgentState::kFault;
    };
    WaitFor(2.0, faulted, &twist);
    const int64_t estop = FirstFrame(
        silent, [&](const haul::can::CanFrame& f) { return f == od::EncodeEstop(Node(0)); });
    const int64_t zero = FirstZero(1, silent);
    const double budget_s = robot_.agent.heartbeat_timeout_s + 1.0 / robot_.agent.control_rate_hz;
    const bool ok = faulted() && zero - silent <= static_cast<int64_t>((budget_s + slack_s_) * 1e9);
    Report(ok, "silent-controller",
           "left Estop " + (estop >= 0 ? Ms(estop - silent) : "never") + ", right zero speed " +
               (zero >= 0 ? Ms(zero - silent) : "never") +
               " after the left heartbeat stopped (heartbeat_timeout_s + one period = " +
               Ms(static_cast<int64_t>(budget_s * 1e9)) + ", slack " + Ms(slack_s_ * 1e9) +
               "), status " + haul::msg::ToString(Status().state) + " bits " +
               std::to_string(Status().fault_bits));
  }

  void CheckShutdown() {
    const int64_t asked = mono_.NowNs();
    kill(agent_pid_, SIGTERM);
    int status = 0;
    pid_t done = 0;
    WaitFor(5.0, [&] { return (done = waitpid(agent_pid_, &status, WNOHANG)) == agent_pid_; });
    const bool exited = done == agent_pid_ && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (done == agent_pid_) agent_pid_ = -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const int64_t zero = FirstZero(1, asked);
    const int64_t idle = FirstFrame(asked, [&](const haul::can::CanFrame& f) {
      return f == od::EncodeSetAxisState(Node(1), od::AxisState::kIdle);
    });
    const bool ok = exited && zero >= 0 && idle >= zero;
    Report(ok, "shutdown",
           std::string(exited ? "agent exited 0" : "agent did not exit 0 within 5 s") +
               (zero >= 0 && idle >= zero ? ", right: Set_Input_Vel 0 then Set_Axis_State IDLE"
                                          : ", no zero-then-idle on the right axis"));
  }

  // Scheduling slack on timing bounds: 30 ms on a (loaded) host and in a QEMU guest (its clock
  // is virtual: the host's load does not reach it); inside user-mode Linux (run_in_vcan.sh sets
  // HAUL_VCAN_GUEST=uml) one virtual CPU traps every system call and a loaded host starves it
  // for 100s of ms, so there the bounds get 250 ms and the host run holds the tight ones.
  const double slack_s_ = IsUmlGuest() ? 0.25 : 0.03;

  static bool IsUmlGuest() {
    const char* guest = std::getenv("HAUL_VCAN_GUEST");
    return guest != nullptr && std::string(guest) == "uml";
  }

  const Args& args_;
  const haul::TeamConfig& team_;
  const haul::RobotConfig& robot_;
  const haul::StopSignal& stop_;
  haul::MonotonicClock mono_;
  haul::WallClock wall_;
  Peer* peer_ = nullptr;
  haul::dds::Participant* participant_ = nullptr;
  std::unique_ptr<haul::msg::Publisher<haul::msg::RobotCommand>> commands_;
  std::mutex status_mutex_;
  haul::msg::RobotStatus status_;
  uint64_t statuses_ = 0;
  uint64_t sequence_ = 0;
  int64_t last_publish_ns_ = 0;
  pid_t agent_pid_ = -1;
  int failures_ = 0;
};

constexpr const char* kOperands = "AGENT CONFIG ROBOT_ID BUS AGENT_LOG";

// The five positional arguments.
Args ReadArgs(const std::vector<std::string>& operands) {
  if (operands.size() != 5) {
    throw haul::UsageError(std::string("expected ") + kOperands + ", got " +
                           std::to_string(operands.size()) + " arguments");
  }
  long long robot = 0;
  std::string error;
  if (!haul::ParseWhole(operands[2], haul::bounds::kRobotId, &robot, &error)) {
    throw haul::UsageError("ROBOT_ID: " + error);
  }
  return {operands[0], operands[1], operands[3], operands[4], static_cast<uint32_t>(robot)};
}

haul::Outcome RunCheck(const std::vector<std::string>& operands, const haul::StopSignal& stop) {
  const Args args = ReadArgs(operands);
  std::signal(SIGALRM, OnAlarm);
  alarm(60);  // the bound: SIGALRM ends a hung run, agent included
  const haul::TeamConfig team = haul::LoadTeamConfig(args.config);
  const haul::RobotConfig* robot = team.FindRobot(args.robot);
  if (robot == nullptr) {
    return {haul::kExitUsage, "no robot " + std::to_string(args.robot) + " in " + args.config};
  }
  Check check(args, team, *robot, stop);
  return check.Run();
}

}  // namespace

// Positional arguments: the tool is run by agent_behaviour_test.sh only.
int main(int argc, char** argv) {
  std::vector<std::string> operands;
  haul::Flags flags("haul-agent-check", kOperands);
  flags.Operands(kOperands, &operands)
      .Footer(
          "Starts haul-agent AGENT with the team file CONFIG as robot ROBOT_ID on BUS (its output\n"
          "in AGENT_LOG) and checks what it does; one PASS or FAIL line per check.\n"
          "exit: 0 every check passed, 1 a check failed, 2 bad arguments or team file, 3 the 60 s\n"
          "bound ran out\n");
  return haul::RunMain(flags, argc, argv, [&operands](const haul::StopSignal& stop) {
    return RunCheck(operands, stop);
  });
}
