#include "haul/robot_agent/agent.h"

#include <linux/can/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "haul/common/bounds.h"

namespace haul::agent {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int64_t kFlagHoldNs = 1000000000;  // transient status bits stay up this long
constexpr int64_t kLogEveryNs = 1000000000;  // throttle for repeated warnings
constexpr size_t kMaxLogLines = 200;
constexpr int64_t kReaderStallMinNs = 1000000000;  // see ReaderStallNs

int64_t Ns(double s) { return static_cast<int64_t>(s * 1e9); }
double S(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// Fixed-point for the numbers an agent meets; a huge or non-finite one in short form (1e+300),
// never hundreds of digits.
std::string Fixed(double v, int digits = 3) {
  if (!(std::abs(v) < 1e9)) return ShortNumber(v);
  char text[48];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

enum class Phase { kCreated, kStarting, kRunning, kAxesIdle, kReEnabling, kFault, kStopped };

enum Side { kLeft = 0, kRight = 1 };
constexpr const char* kSideName[2] = {"left", "right"};
constexpr uint32_t kSilentBit[2] = {msg::kFaultLeftSilent, msg::kFaultRightSilent};
constexpr uint32_t kMotorBit[2] = {msg::kFaultLeftMotor, msg::kFaultRightMotor};

}  // namespace

// Everything behind the agent's mutex.
class Agent::State {
 public:
  State(const RobotConfig& robot, can::CanBus& bus, const Clock& wall)
      : robot_(robot),
        bus_(bus),
        wall_(wall),
        geometry_{robot.wheel_radius_m, robot.wheel_separation_m},
        odometry_(geometry_) {
    drivers_[kLeft] = MakeMotorDriver(robot.can.protocol, robot.can.left_node_id);
    drivers_[kRight] = MakeMotorDriver(robot.can.protocol, robot.can.right_node_id);
    direction_[kLeft] = robot.left_direction;
    direction_[kRight] = robot.right_direction;
    filters_ = Agent::ReceiveFilters(robot);
  }

  // ---- inputs ----
  void Start(int64_t now) {
    std::vector<can::CanFrame> out;
    for (auto& d : drivers_) d->Enable(&out);
    phase_ = Phase::kStarting;
    enable_started_ns_ = now;
    Log("",
        "enabling both axes (" + std::string(ToString(robot_.can.protocol)) + " nodes " +
            std::to_string(robot_.can.left_node_id) + "/" +
            std::to_string(robot_.can.right_node_id) + "), waiting up to " +
            Fixed(robot_.agent.start_timeout_s, 1) + " s for closed-loop control",
        now);
    Send(out, now);
  }

  void OnCommand(const msg::RobotCommand& c, int64_t now) {
    if (c.robot_id != robot_.id) {
      ++counters_.other_robot;
      return;
    }
    uint64_t* counter = nullptr;
    const std::string problem = Check(c, now, &counter);
    if (!problem.empty()) {
      ++*counter;
      last_reject_ns_ = now;
      Log(problem.substr(0, problem.find(' ')),
          "rejected command " + std::to_string(c.sequence_number) + ": " + problem, now);
      return;
    }
    ++counters_.accepted;
    command_ = c;
    command_rx_ns_ = now;
    has_command_ = true;
    have_sequence_ = true;
    planner_lost_ = false;
    unacted_command_ = true;
  }

  void OnPlannerLiveliness(int alive_writers, int64_t now) {
    if (alive_writers > 0 || planner_lost_ || !has_command_) return;
    planner_lost_ = true;
    ++counters_.planner_lost;
    Log("", "planner lost (command writer liveliness): stopping as for a stale command", now);
  }

  void OnFrame(const can::CanFrame& frame, int64_t now) {
    if (frame.error) {
      ++counters_.bus_error_frames;
      last_bus_error_ns_ = now;
      if ((frame.id & CAN_ERR_BUSOFF) != 0) bus_off_ = true;
      Log("bus", "CAN error frame: " + can::DescribeErrorFrame(frame), now);
      return;
    }
    ++counters_.frames_heard;
    if (!Wanted(frame)) ++counters_.foreign_frames;
    std::vector<can::CanFrame> out;
    for (auto& d : drivers_) {
      if (d->Handle(frame, now, &out)) break;
    }
    Send(out, now);
  }

  void OnBusDrained(int64_t drained_ns) { drained_ns_ = std::max(drained_ns_, drained_ns); }

  StepReport Step(int64_t now) {
    std::vector<can::CanFrame> out;
    StepReport report;
    if (unacted_command_ && phase_ == Phase::kRunning) {
      report.command_rx_ns = command_rx_ns_;
      report.command_source_frame = command_.source_frame_number;
      report.command_latency = command_.latency;
    }
    unacted_command_ = false;
    if (phase_ != Phase::kCreated && phase_ != Phase::kStopped) CheckControllers(now, &out);
    switch (phase_) {
      case Phase::kStarting:
      case Phase::kReEnabling:
        StepEnabling(now, &out);
        break;
      case Phase::kRunning:
        StepRunning(now, &out);
        break;
      case Phase::kAxesIdle:
        if (Fresh(now)) Reenable(now, &out);
        break;
      case Phase::kFault:
        StepFault(now, &out);
        break;
      case Phase::kCreated:
      case Phase::kStopped:
        break;
    }
    UpdateOdometry();
    last_step_ns_ = now;
    report.frames = out.size();
    Send(out, now);
    return report;
  }

  void Stop(int64_t now) {
    std::vector<can::CanFrame> out;
    for (int side : {kLeft, kRight}) {
      if (!estopped_[side]) drivers_[side]->Disable(&out);
    }
    phase_ = Phase::kStopped;
    setpoint_ = {};
    Log("", "stopping: zero speed and axes idle", now);
    Send(out, now);
  }

  // ---- outputs ----
  msg::RobotStatus Status(int64_t now) const {
    msg::RobotStatus s;
    s.robot_id = robot_.id;
    s.created_at_ns = wall_.NowNs();
    s.state = PublicState(now);
    s.fault_bits = fault_bits_;
    if (has_command_ && !Fresh(now) && phase_ != Phase::kStopped) {
      s.fault_bits |= msg::kFaultCommandStale;
    }
    if (last_reject_ns_ >= 0 && now - last_reject_ns_ < kFlagHoldNs) {
      s.fault_bits |= msg::kFaultBadCommand;
    }
    if (last_bus_error_ns_ >= 0 && now - last_bus_error_ns_ < kFlagHoldNs) {
      s.fault_bits |= msg::kFaultCanBus;
    }
    s.left_wheel_radps = MotorToWheel(kLeft, drivers_[kLeft]->feedback().vel_rev_s);
    s.right_wheel_radps = MotorToWheel(kRight, drivers_[kRight]->feedback().vel_rev_s);
    s.odom_pose = odometry_.pose();
    s.last_command_sequence = has_command_ ? command_.sequence_number : 0;
    s.command_age_ns = has_command_ ? now - command_rx_ns_ : -1;
    s.commands = {counters_.accepted,          counters_.rejected_malformed,
                  counters_.rejected_out_of_range, counters_.rejected_expired,
                  counters_.rejected_sequence, counters_.other_robot};
    return s;
  }

  bool ready() const { return ready_; }
  const std::string& start_error() const { return start_error_; }
  AgentCounters counters() const {
    AgentCounters c = counters_;
    for (const auto& d : drivers_) c.nonfinite_inputs += d->feedback().nonfinite_dropped;
    return c;
  }
  std::vector<std::string> TakeLog() { return std::exchange(log_, {}); }
  void OnDeadlineMissed() { ++counters_.deadline_missed; }

  std::vector<can::CanFrame> SteadyStateFrames(const Twist2& twist, std::string* error) const {
    *error = CheckRange(twist);
    if (!error->empty()) return {};
    std::vector<can::CanFrame> out;
    const WheelSpeeds w = Target(twist);
    if (!SafeSetpoint(kLeft, w.left_radps) || !SafeSetpoint(kRight, w.right_radps)) {
      *error = "the wheel setpoints " + Fixed(w.left_radps) + ", " + Fixed(w.right_radps) +
               " rad/s are not finite or beyond max_wheel_speed_radps";
      return {};
    }
    AppendVelocities(w, &out);
    return out;
  }

 private:
  // ---- command checks ----
  std::string CheckRange(const Twist2& t) const {
    if (!std::isfinite(t.linear_mps)) return "twist.linear_mps is not finite";
    if (!std::isfinite(t.angular_radps)) return "twist.angular_radps is not finite";
    if (std::abs(t.linear_mps) > robot_.max_linear_mps * (1.0 + 1e-9)) {
      return "twist.linear_mps " + Fixed(t.linear_mps) + " is outside +-" +
             Fixed(robot_.max_linear_mps) + " (max_linear_mps)";
    }
    if (std::abs(t.angular_radps) > robot_.max_angular_radps * (1.0 + 1e-9)) {
      return "twist.angular_radps " + Fixed(t.angular_radps) + " is outside +-" +
             Fixed(robot_.max_angular_radps) + " (max_angular_radps)";
    }
    return "";
  }

  std::string Check(const msg::RobotCommand& c, int64_t now, uint64_t** counter) {
    std::string problem = msg::CheckRobotCommand(c);
    *counter = &counters_.rejected_malformed;
    if (!problem.empty()) return problem;
    *counter = &counters_.rejected_out_of_range;
    problem = CheckRange(c.twist);
    if (!problem.empty()) return problem;
    const int64_t wall_now = wall_.NowNs();
    if (c.expires_ns <= wall_now) {
      *counter = &counters_.rejected_expired;
      return "expired " + Fixed(S(SaturatingSubNs(wall_now, c.expires_ns)) * 1e3, 1) + " ms ago";
    }
    // After a long silence (idle) or a lost planner the planner may have restarted and begun
    // its sequence again: a new session accepts any sequence.
    const bool new_session =
        !have_sequence_ || planner_lost_ || now - command_rx_ns_ > Ns(robot_.agent.idle_timeout_s);
    if (!new_session && c.sequence_number <= command_.sequence_number) {
      *counter = &counters_.rejected_sequence;
      return "sequence " + std::to_string(c.sequence_number) + " is not after " +
             std::to_string(command_.sequence_number);
    }
    return "";
  }

  bool Fresh(int64_t now) const {
    return has_command_ && !planner_lost_ && now - command_rx_ns_ <= Ns(robot_.cmd_timeout_s) &&
           wall_.NowNs() < command_.expires_ns;
  }

  // ---- phases ----
  void StepEnabling(int64_t now, std::vector<can::CanFrame>* out) {
    // A controller whose own watchdog expired while no agent fed it (this agent was killed and
    // restarted) is re-armed once: its error cleared, closed loop asked again. Other errors stay.
    for (int side : {kLeft, kRight}) {
      const AxisFeedback& f = drivers_[side]->feedback();
      if (f.enabled || !f.error || watchdog_cleared_[side]) continue;
      if (!drivers_[side]->ClearWatchdogError(out)) continue;
      watchdog_cleared_[side] = true;
      drivers_[side]->Enable(out);
      Log("",
          Axis(side) + " reports " + f.error_text +
              " (its watchdog expired while no agent fed it): errors cleared, enabling again",
          now);
    }
    if (drivers_[kLeft]->feedback().enabled && drivers_[kRight]->feedback().enabled) {
      Log("",
          "both axes in closed-loop control after " + Fixed(S(now - enable_started_ns_), 3) + " s",
          now);
      ready_ = true;
      phase_ = Phase::kRunning;
      setpoint_ = {};
      ramp_start_ns_ = -1;
      running_since_ns_ = now;
      StepRunning(now, out);
      return;
    }
    if (now - enable_started_ns_ <= Ns(robot_.agent.start_timeout_s)) return;
    uint32_t bits = 0;
    std::string why;
    for (int side : {kLeft, kRight}) {
      const AxisFeedback& f = drivers_[side]->feedback();
      if (f.enabled) continue;
      bits |= f.last_status_ns < 0 ? kSilentBit[side] : kMotorBit[side];
      if (!why.empty()) why += "; ";
      why += Axis(side) + " did not report closed-loop control within " +
             Fixed(robot_.agent.start_timeout_s, 1) + " s: " +
             (f.last_status_ns < 0
                  ? std::string("no heartbeat heard")
                  : "last heartbeat says " + f.state + (f.error ? ", " + f.error_text : ""));
    }
    if (phase_ == Phase::kStarting) start_error_ = why;
    EnterFault(bits, why, now, out);
  }

  void StepRunning(int64_t now, std::vector<can::CanFrame>* out) {
    const double dt_s = std::clamp(S(now - last_step_ns_), 0.0, 2.0 / robot_.agent.control_rate_hz);
    if (Fresh(now)) {
      ramp_start_ns_ = -1;
      const Twist2 twist = command_.mode == msg::RobotMode::kStop ? Twist2{} : command_.twist;
      setpoint_ =
          LimitAcceleration(setpoint_, Target(twist), robot_.agent.max_wheel_accel_radps2, dt_s);
    } else {
      RampDown(now);
      const int64_t quiet_since = std::max(has_command_ ? command_rx_ns_ : 0, running_since_ns_);
      if (now - quiet_since > Ns(robot_.agent.idle_timeout_s)) {
        for (auto& d : drivers_) d->Disable(out);
        phase_ = Phase::kAxesIdle;
        setpoint_ = {};
        Log("", "no command for " + Fixed(robot_.agent.idle_timeout_s, 1) + " s: axes idle", now);
        return;
      }
    }
    SendSetpoint(now, out);
  }

  // The last step before the Set_Input_Vel frames: a setpoint that is not finite or is beyond
  // the wheel limit (a bug, or numbers no Validate saw) is refused, and the robot stops.
  void SendSetpoint(int64_t now, std::vector<can::CanFrame>* out) {
    if (SafeSetpoint(kLeft, setpoint_.left_radps) && SafeSetpoint(kRight, setpoint_.right_radps)) {
      AppendVelocities(setpoint_, out);
      return;
    }
    ++counters_.unsafe_setpoints;
    const std::string why = "refused wheel setpoints " + ShortNumber(setpoint_.left_radps) + ", " +
                            ShortNumber(setpoint_.right_radps) +
                            " rad/s (not finite or beyond max_wheel_speed_radps " +
                            ShortNumber(robot_.max_wheel_speed_radps) + ")";
    EnterFault(msg::kFaultUnsafeSetpoint, why, now, out);
    AppendVelocities({}, out);
  }

  // Finite, within the wheel limit, and within the motor-speed ceiling of the bounds table (so
  // also within float32 on the bus).
  bool SafeSetpoint(int side, double wheel_radps) const {
    const double motor_rev_s = WheelToMotor(side, wheel_radps);
    return std::isfinite(wheel_radps) && std::isfinite(motor_rev_s) &&
           std::abs(motor_rev_s) <= bounds::kMotorSpeedRevS.max &&
           std::abs(wheel_radps) <= robot_.max_wheel_speed_radps * (1.0 + 1e-9);
  }

  // Both wheels scaled by one factor falling linearly to zero over stop_ramp_s.
  void RampDown(int64_t now) {
    if (ramp_start_ns_ < 0) {
      ramp_start_ns_ = std::min(now, last_step_ns_);  // the ramp's first step already slows
      ramp_from_ = setpoint_;
      if (has_command_) {
        Log("",
            "no fresh command (" + std::string(planner_lost_ ? "planner lost" : "stale") +
                "): wheels to zero within " + Fixed(robot_.agent.stop_ramp_s, 2) + " s",
            now);
      }
    }
    const double ramp_s = robot_.agent.stop_ramp_s;
    const double scale = ramp_s > 0.0 ? std::max(0.0, 1.0 - S(now - ramp_start_ns_) / ramp_s) : 0.0;
    setpoint_ = {ramp_from_.left_radps * scale, ramp_from_.right_radps * scale};
  }

  void Reenable(int64_t now, std::vector<can::CanFrame>* out) {
    for (auto& d : drivers_) d->Enable(out);
    phase_ = Phase::kReEnabling;
    enable_started_ns_ = now;
    Log("", "fresh command while idle: enabling both axes", now);
  }

  // Until idle_timeout_s after the fault the axes not estopped hold zero speed, then idle.
  void StepFault(int64_t now, std::vector<can::CanFrame>* out) {
    const bool idle_now = now - fault_since_ns_ > Ns(robot_.agent.idle_timeout_s);
    for (int side : {kLeft, kRight}) {
      if (estopped_[side] || healthy_idled_) continue;
      if (idle_now) {
        drivers_[side]->Disable(out);
      } else {
        drivers_[side]->Velocity(0.0, out);
      }
    }
    if (idle_now && !healthy_idled_) {
      healthy_idled_ = true;
      Log("", "fault: remaining axes idle after " + Fixed(robot_.agent.idle_timeout_s, 1) + " s",
          now);
    }
  }

  // How long the CAN reader may go without draining its queue: beyond this it is stuck, and
  // a controller's silence could go unseen.
  int64_t ReaderStallNs() const {
    return std::max<int64_t>(kReaderStallMinNs, 3 * Ns(robot_.agent.heartbeat_timeout_s));
  }

  // A silent, failing or dropped-out controller is a fault (latched). Silence is judged on the
  // bus's evidence: frames count from when they arrived, and only up to the time the reader
  // last drained its queue (OnBusDrained), so a reader that is late is not mistaken for a
  // controller that is quiet.
  void CheckControllers(int64_t now, std::vector<can::CanFrame>* out) {
    if (bus_off_ && (fault_bits_ & msg::kFaultCanBus) == 0) {
      EnterFault(msg::kFaultCanBus, "CAN bus-off", now, out);
    }
    if (drained_ns_ >= 0 && now - drained_ns_ > ReaderStallNs() &&
        (fault_bits_ & msg::kFaultCanBus) == 0) {
      EnterFault(
          msg::kFaultCanBus,
          "the CAN reader has not caught up with the bus for " + Fixed(S(now - drained_ns_)) + " s",
          now, out);
    }
    if (phase_ == Phase::kStarting) return;  // the start-up wait judges the controllers
    const int64_t horizon = drained_ns_ < 0 ? now : std::min(now, drained_ns_);
    for (int side : {kLeft, kRight}) {
      if (estopped_[side]) continue;
      const AxisFeedback& f = drivers_[side]->feedback();
      const int64_t heard = std::max(f.last_status_ns, enable_started_ns_);
      if (horizon - heard > Ns(robot_.agent.heartbeat_timeout_s)) {
        EnterFault(kSilentBit[side],
                   Axis(side) + " silent for " + Fixed(S(horizon - heard)) +
                       " s (heartbeat_timeout_s " + Fixed(robot_.agent.heartbeat_timeout_s) + ")",
                   now, out, side);
      } else if (f.error) {
        EnterFault(kMotorBit[side], Axis(side) + " reports " + f.error_text, now, out, side);
      } else if (phase_ == Phase::kRunning && !f.enabled) {
        EnterFault(kMotorBit[side], Axis(side) + " left closed-loop control (now " + f.state + ")",
                   now, out, side);
      }
    }
  }

  // `failed_side` gets an Estop; the other wheel is commanded to zero from here on.
  void EnterFault(uint32_t bits, const std::string& why, int64_t now,
                  std::vector<can::CanFrame>* out, int failed_side = -1) {
    fault_bits_ |= bits;
    if (failed_side >= 0) {
      drivers_[failed_side]->Estop(out);
      estopped_[failed_side] = true;
    }
    if (phase_ != Phase::kFault) fault_since_ns_ = now;
    phase_ = Phase::kFault;
    setpoint_ = {};
    Log("",
        "FAULT: " + why +
            (failed_side >= 0 ? "; Estop sent to it, the other wheel held at zero"
                              : "; wheels held at zero"),
        now);
  }

  // ---- helpers ----
  WheelSpeeds Target(const Twist2& twist) const {
    return SaturateKeepingCurvature(TwistToWheels(twist, geometry_), robot_.max_wheel_speed_radps);
  }

  void AppendVelocities(const WheelSpeeds& w, std::vector<can::CanFrame>* out) const {
    drivers_[kLeft]->Velocity(WheelToMotor(kLeft, w.left_radps), out);
    drivers_[kRight]->Velocity(WheelToMotor(kRight, w.right_radps), out);
  }

  double WheelToMotor(int side, double wheel_radps) const {
    return wheel_radps * robot_.gear_ratio * direction_[side] / kTwoPi;
  }
  double MotorToWheel(int side, double motor_rev_s) const {
    return motor_rev_s * kTwoPi / robot_.gear_ratio * direction_[side];
  }

  void UpdateOdometry() {
    const AxisFeedback& l = drivers_[kLeft]->feedback();
    const AxisFeedback& r = drivers_[kRight]->feedback();
    if (l.last_encoder_ns < 0 || r.last_encoder_ns < 0) return;
    odometry_.Update(MotorToWheel(kLeft, l.pos_rev), MotorToWheel(kRight, r.pos_rev));
  }

  std::string Axis(int side) const {
    return std::string(kSideName[side]) + " motor controller (node " +
           std::to_string(drivers_[side]->node_id()) + ")";
  }

  msg::AgentState PublicState(int64_t now) const {
    switch (phase_) {
      case Phase::kCreated:
      case Phase::kStarting:
        return msg::AgentState::kStarting;
      case Phase::kRunning:
        return Fresh(now) ? msg::AgentState::kActive : msg::AgentState::kIdle;
      case Phase::kAxesIdle:
      case Phase::kReEnabling:
        return msg::AgentState::kIdle;
      case Phase::kFault:
        return msg::AgentState::kFault;
      case Phase::kStopped:
        return msg::AgentState::kStopping;
    }
    return msg::AgentState::kFault;
  }

  void Send(const std::vector<can::CanFrame>& frames, int64_t now) {
    for (const can::CanFrame& f : frames) {
      switch (bus_.Send(f)) {
        case can::SendResult::kOk:
          ++counters_.frames_sent;
          break;
        case can::SendResult::kBackPressure:
          ++counters_.send_back_pressure;
          Log("backpressure",
              "CAN transmit queue full: frame " + can::ToCandump(f) + " dropped (" +
                  std::to_string(counters_.send_back_pressure) + " so far)",
              now);
          break;
        case can::SendResult::kError:
          ++counters_.send_errors;
          last_bus_error_ns_ = now;
          Log("senderror", bus_.last_error(), now);
          break;
      }
    }
  }

  // `key` empty: always logged; else at most once per second per key, with a count.
  void Log(const std::string& key, const std::string& text, int64_t now) {
    if (!key.empty()) {
      Throttle& t = throttles_[key];
      if (t.last_ns >= 0 && now - t.last_ns < kLogEveryNs) {
        ++t.suppressed;
        return;
      }
      const uint64_t suppressed = std::exchange(t.suppressed, 0);
      t.last_ns = now;
      if (suppressed > 0) {
        Push(text + " (and " + std::to_string(suppressed) + " more like it in the last second)");
        return;
      }
    }
    Push(text);
  }
  void Push(const std::string& line) {
    if (log_.size() < kMaxLogLines) log_.push_back(line);
  }

  struct Throttle {
    int64_t last_ns = -1;
    uint64_t suppressed = 0;
  };

  const RobotConfig robot_;
  can::CanBus& bus_;
  const Clock& wall_;
  const DiffDriveGeometry geometry_;
  std::unique_ptr<MotorDriver> drivers_[2];
  int direction_[2] = {1, 1};
  WheelOdometry odometry_;

  Phase phase_ = Phase::kCreated;
  bool ready_ = false;
  std::string start_error_;
  int64_t enable_started_ns_ = 0;
  int64_t running_since_ns_ = 0;
  int64_t last_step_ns_ = 0;

  msg::RobotCommand command_;
  bool has_command_ = false;
  bool have_sequence_ = false;
  bool planner_lost_ = false;
  bool unacted_command_ = false;
  int64_t command_rx_ns_ = 0;
  int64_t last_reject_ns_ = -1;

  WheelSpeeds setpoint_;
  WheelSpeeds ramp_from_;
  int64_t ramp_start_ns_ = -1;

  uint32_t fault_bits_ = 0;
  int64_t fault_since_ns_ = 0;
  bool estopped_[2] = {false, false};
  bool watchdog_cleared_[2] = {false, false};  // ClearWatchdogError done once per start
  bool healthy_idled_ = false;
  bool bus_off_ = false;
  int64_t last_bus_error_ns_ = -1;
  int64_t drained_ns_ = -1;  // every frame that arrived by then was passed in; -1: not said

  AgentCounters counters_;
  std::map<std::string, Throttle> throttles_;
  std::vector<std::string> log_;
  std::vector<can::CanFilter> filters_;  // ReceiveFilters: what the bus should deliver

  bool Wanted(const can::CanFrame& frame) const {
    for (const can::CanFilter& f : filters_) {
      if ((frame.id & f.mask) == (f.id & f.mask)) return true;
    }
    return false;
  }
};

Agent::Agent(const RobotConfig& robot, can::CanBus& bus, const Clock& wall_clock)
    : state_(std::make_unique<State>(robot, bus, wall_clock)) {}
Agent::~Agent() = default;

std::vector<can::CanFilter> Agent::ReceiveFilters(const RobotConfig& robot) {
  std::vector<can::CanFilter> filters;
  for (uint32_t node : {robot.can.left_node_id, robot.can.right_node_id}) {
    for (const can::CanFilter& f : MakeMotorDriver(robot.can.protocol, node)->ReceiveFilters()) {
      filters.push_back(f);
    }
  }
  return filters;
}

std::vector<can::CanFrame> Agent::StopFrames(const RobotConfig& robot) {
  std::vector<can::CanFrame> frames;
  for (uint32_t node : {robot.can.left_node_id, robot.can.right_node_id}) {
    MakeMotorDriver(robot.can.protocol, node)->Disable(&frames);
  }
  return frames;
}

void Agent::Start(int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_->Start(now_ns);
}
void Agent::OnCommand(const msg::RobotCommand& command, int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_->OnCommand(command, now_ns);
}
void Agent::OnPlannerLiveliness(int alive_writers, int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_->OnPlannerLiveliness(alive_writers, now_ns);
}
void Agent::OnDeadlineMissed() {
  std::lock_guard<std::mutex> lock(mutex_);
  state_->OnDeadlineMissed();
}
void Agent::OnFrame(const can::CanFrame& frame, int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_->OnFrame(frame, now_ns);
}
void Agent::OnBusDrained(int64_t drained_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_->OnBusDrained(drained_ns);
}
StepReport Agent::Step(int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_->Step(now_ns);
}
void Agent::Stop(int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_->Stop(now_ns);
}
msg::RobotStatus Agent::Status(int64_t now_ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_->Status(now_ns);
}
bool Agent::ready() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_->ready();
}
std::string Agent::start_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_->start_error();
}
AgentCounters Agent::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_->counters();
}
std::vector<std::string> Agent::TakeLog() {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_->TakeLog();
}
std::vector<can::CanFrame> Agent::SteadyStateFrames(const Twist2& twist, std::string* error) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_->SteadyStateFrames(twist, error);
}

}  // namespace haul::agent
