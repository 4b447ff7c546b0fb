// The agent's logic on a ManualClock and an in-memory bus, with two simulated ODrive axes.
#include "haul/robot_agent/agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "haul/can/odrive_can_simple.h"
#include "haul/sim/odrive_axis_sim.h"

namespace haul::agent {
namespace {

namespace od = can::odrive;
constexpr int64_t kMs = 1000000;
constexpr double kTwoPi = 6.283185307179586;

RobotConfig Robot() {
  RobotConfig r;
  r.id = 1;
  r.can.left_node_id = 1;
  r.can.right_node_id = 2;
  return r;  // defaults: 50 Hz, stop ramp 0.25 s, idle 5 s, heartbeat 0.3 s, start 3 s
}

struct Sent {
  int64_t t_ns;
  can::CanFrame frame;
};

class AgentTest : public ::testing::Test {
 protected:
  explicit AgentTest(RobotConfig robot = Robot())
      : robot_(robot),
        wall_(1800000000LL * 1000000000LL),
        agent_bus_(hub_.Connect({Agent::ReceiveFilters(robot), true, 0})),
        peer_bus_(hub_.Connect()),
        agent_(robot_, *agent_bus_, wall_),
        axes_{od::AxisSim(Options(1)), od::AxisSim(Options(2))} {}

  static od::AxisSimOptions Options(uint32_t node) {
    od::AxisSimOptions o;
    o.node_id = node;
    o.vel_ramp_rev_s2 = 0.0;
    return o;
  }

  // One control period: controllers answer, the agent reads (and says its queue is drained)
  // and steps, the peer records.
  void Tick(int64_t dt_ns = 20 * kMs) {
    now_ += dt_ns;
    wall_.AdvanceNs(dt_ns);
    std::vector<can::CanFrame> feedback;
    for (auto& a : axes_) a.Advance(now_, &feedback);
    for (const auto& f : feedback) peer_bus_->Send(f);
    can::CanFrame f;
    while (agent_bus_->Receive(&f, 0) == can::ReceiveResult::kFrame) agent_.OnFrame(f, now_);
    agent_.OnBusDrained(now_);
    StepAndRecord();
  }
  // A control period in which the agent's CAN reader is not scheduled: the controllers'
  // frames wait in `unread` with the time they arrived.
  void TickWithoutReading(std::vector<std::pair<can::CanFrame, int64_t>>* unread) {
    now_ += 20 * kMs;
    wall_.AdvanceNs(20 * kMs);
    std::vector<can::CanFrame> feedback;
    for (auto& a : axes_) a.Advance(now_, &feedback);
    for (const auto& f : feedback) unread->emplace_back(f, now_);
    agent_.OnCommand(Command(++seq_, 0.2, 0.0), now_);
    StepAndRecord();
  }
  void StepAndRecord() {
    agent_.Step(now_);
    can::CanFrame f;
    while (peer_bus_->Receive(&f, 0) == can::ReceiveResult::kFrame) {
      sent_.push_back({now_, f});
      for (auto& a : axes_) a.Handle(f);
    }
    for (auto& line : agent_.TakeLog()) log_ += line + "\n";
  }
  void RunFor(double s) {
    for (int64_t end = now_ + static_cast<int64_t>(s * 1e9); now_ < end;) Tick();
  }
  void StartAndWaitReady() {
    agent_.Start(now_);
    RunFor(0.2);
    ASSERT_TRUE(agent_.ready()) << log_;
  }

  msg::RobotCommand Command(uint64_t seq, double v, double w) {
    msg::RobotCommand c;
    c.robot_id = robot_.id;
    c.sequence_number = seq;
    c.created_at_ns = wall_.NowNs();
    c.expires_ns = c.created_at_ns + 500 * kMs;
    c.mode = msg::RobotMode::kDrive;
    c.twist = {v, w};
    return c;
  }
  // Commands at 50 Hz for `s` seconds, one per tick.
  void Drive(double v, double w, double s) {
    for (int64_t end = now_ + static_cast<int64_t>(s * 1e9); now_ < end;) {
      agent_.OnCommand(Command(++seq_, v, w), now_);
      Tick();
    }
  }

  // The last Set_Input_Vel to `node`, as wheel rad/s forward-positive.
  double LastWheel(uint32_t node) const {
    for (auto it = sent_.rbegin(); it != sent_.rend(); ++it) {
      if (od::NodeOf(it->frame.id) != node) continue;
      if (const auto v = od::DecodeSetInputVel(it->frame)) {
        const int dir = node == 1 ? robot_.left_direction : robot_.right_direction;
        return v->vel_rev_s * kTwoPi / robot_.gear_ratio * dir;
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  }
  bool SentSince(int64_t t_ns, const can::CanFrame& frame) const {
    for (const Sent& s : sent_) {
      if (s.t_ns >= t_ns && s.frame == frame) return true;
    }
    return false;
  }
  msg::RobotStatus Status() const { return agent_.Status(now_); }

  RobotConfig robot_;
  ManualClock wall_;
  int64_t now_ = 1000 * kMs;
  can::MemoryCanHub hub_;
  std::unique_ptr<can::CanBus> agent_bus_;
  std::unique_ptr<can::CanBus> peer_bus_;
  Agent agent_;
  od::AxisSim axes_[2];
  std::vector<Sent> sent_;
  std::string log_;
  uint64_t seq_ = 0;
};

// What --stop-motors sends: the same zero-then-idle as a normal shutdown, for both nodes.
TEST(AgentStopFrames, AreZeroSpeedThenIdleForBothAxes) {
  RobotConfig r = Robot();
  r.can.left_node_id = 5;
  r.can.right_node_id = 6;
  const std::vector<can::CanFrame> frames = Agent::StopFrames(r);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0], od::EncodeSetInputVel(5, {0.0f, 0.0f}));
  EXPECT_EQ(frames[1], od::EncodeSetAxisState(5, od::AxisState::kIdle));
  EXPECT_EQ(frames[2], od::EncodeSetInputVel(6, {0.0f, 0.0f}));
  EXPECT_EQ(frames[3], od::EncodeSetAxisState(6, od::AxisState::kIdle));
}

TEST_F(AgentTest, StartSetsVelocityRampModeAndClosedLoopThenWaitsForTheHeartbeat) {
  agent_.Start(now_);
  EXPECT_EQ(Status().state, msg::AgentState::kStarting);
  Tick();
  for (uint32_t node : {1u, 2u}) {
    EXPECT_TRUE(SentSince(0, od::EncodeSetControllerMode(
                                 node, {od::ControlMode::kVelocity, od::InputMode::kVelRamp})));
    EXPECT_TRUE(SentSince(0, od::EncodeSetAxisState(node, od::AxisState::kClosedLoopControl)));
  }
  EXPECT_EQ(sent_[0].frame,
            od::EncodeSetControllerMode(1, {od::ControlMode::kVelocity, od::InputMode::kVelRamp}))
      << "mode before state";
  RunFor(0.2);
  EXPECT_TRUE(agent_.ready());
  EXPECT_EQ(Status().state, msg::AgentState::kIdle);
  EXPECT_EQ(Status().fault_bits, 0u);
  EXPECT_EQ(LastWheel(1), 0.0);
}

TEST_F(AgentTest, StartWaitIsBoundedAndNamesTheSilentController) {
  axes_[1].SetSilent(true);
  agent_.Start(now_);
  RunFor(2.9);
  EXPECT_EQ(agent_.start_error(), "");
  RunFor(0.2);
  EXPECT_EQ(agent_.start_error(),
            "right motor controller (node 2) did not report closed-loop control within 3.0 s: "
            "no heartbeat heard");
  EXPECT_EQ(Status().state, msg::AgentState::kFault);
  EXPECT_EQ(Status().fault_bits, static_cast<uint32_t>(msg::kFaultRightSilent));
}

TEST_F(AgentTest, StartWaitNamesAControllerThatStaysIdleWithAnError) {
  axes_[0].SetAxisError(0x100);
  agent_.Start(now_);
  RunFor(3.1);
  EXPECT_EQ(agent_.start_error(),
            "left motor controller (node 1) did not report closed-loop control within 3.0 s: "
            "last heartbeat says idle, axis error 0x00000100");
}

TEST_F(AgentTest, StartReArmsAControllerWhoseWatchdogExpiredWhileNoAgentFedIt) {
  // What a killed agent leaves behind: the controller's own watchdog latched its error and
  // dropped it to idle. The restarted agent clears that error (once) and closes the loop.
  axes_[1].SetAxisError(od::kAxisErrorWatchdogTimerExpired);
  agent_.Start(now_);
  RunFor(0.4);
  EXPECT_TRUE(agent_.ready()) << log_;
  EXPECT_TRUE(SentSince(0, od::EncodeClearErrors(2)));
  EXPECT_FALSE(SentSince(0, od::EncodeClearErrors(1))) << "only the axis that needed it";
  EXPECT_EQ(axes_[1].axis_error(), 0u);
  EXPECT_EQ(Status().fault_bits, 0u);
  EXPECT_NE(log_.find("right motor controller (node 2) reports axis error 0x00000800 (its "
                      "watchdog expired while no agent fed it): errors cleared"),
            std::string::npos)
      << log_;
}

TEST_F(AgentTest, StartLeavesAnyOtherControllerErrorLatched) {
  axes_[0].SetAxisError(od::kAxisErrorWatchdogTimerExpired | 0x100);
  agent_.Start(now_);
  RunFor(3.1);
  EXPECT_FALSE(agent_.ready());
  EXPECT_FALSE(SentSince(0, od::EncodeClearErrors(1)));
  EXPECT_NE(agent_.start_error().find("axis error 0x00000900"), std::string::npos)
      << agent_.start_error();
}

TEST_F(AgentTest, StepReportsTheMocapFrameOfTheCommandItActsOn) {
  StartAndWaitReady();
  msg::RobotCommand c = Command(++seq_, 0.1, 0.0);
  c.source_frame_number = 4711;
  agent_.OnCommand(c, now_);
  const StepReport first = agent_.Step(now_);
  EXPECT_EQ(first.command_source_frame, 4711u);
  EXPECT_GE(first.command_rx_ns, 0);
  EXPECT_GT(first.frames, 0u);
  // The same command is acted on once: the next step reports none.
  const StepReport second = agent_.Step(now_ + 20 * kMs);
  EXPECT_EQ(second.command_rx_ns, -1);
}

TEST_F(AgentTest, FollowsTheTwistWithinTheAccelerationLimit) {
  StartAndWaitReady();
  agent_.OnCommand(Command(++seq_, 0.2, 0.0), now_);
  Tick();
  const double target = 0.2 / robot_.wheel_radius_m;  // 6.06 rad/s
  EXPECT_NEAR(LastWheel(1), robot_.agent.max_wheel_accel_radps2 * 0.02, 1e-5);
  Drive(0.2, 0.0, 0.5);
  EXPECT_NEAR(LastWheel(1), target, 1e-5);
  EXPECT_NEAR(LastWheel(2), target, 1e-5);
  EXPECT_EQ(Status().state, msg::AgentState::kActive);
  EXPECT_EQ(Status().last_command_sequence, seq_);
  EXPECT_NEAR(Status().left_wheel_radps, target, 1e-4) << "measured, from encoder estimates";
  EXPECT_GT(Status().odom_pose.x_m, 0.05);
}

TEST_F(AgentTest, SaturatedWheelKeepsTheCurvature) {
  StartAndWaitReady();
  Drive(0.26, 1.82, 1.0);
  const double l = LastWheel(1), r = LastWheel(2);
  EXPECT_NEAR(std::max(std::abs(l), std::abs(r)), robot_.max_wheel_speed_radps, 1e-5);
  const WheelSpeeds wanted = TwistToWheels({0.26, 1.82}, {0.033, 0.287});
  EXPECT_NEAR(l / r, wanted.left_radps / wanted.right_radps, 1e-5);
}

TEST_F(AgentTest, StaleCommandRampsBothWheelsToZeroWithinStopRampKeepingCurvature) {
  StartAndWaitReady();
  Drive(0.2, 0.5, 1.0);
  const double l0 = LastWheel(1), r0 = LastWheel(2);
  const int64_t last_command = now_ - 20 * kMs;
  const int64_t timeout_ns = static_cast<int64_t>(robot_.cmd_timeout_s * 1e9);
  while (now_ + 20 * kMs <= last_command + timeout_ns) Tick();
  EXPECT_DOUBLE_EQ(LastWheel(1), l0) << "still fresh";
  Tick();
  EXPECT_LT(std::abs(LastWheel(1)), std::abs(l0)) << "ramp started within one period";
  EXPECT_NEAR(LastWheel(1) / LastWheel(2), l0 / r0, 1e-5);
  EXPECT_NE(Status().fault_bits & msg::kFaultCommandStale, 0u);
  while (now_ <
         last_command +
             static_cast<int64_t>((robot_.cmd_timeout_s + robot_.agent.stop_ramp_s + 0.02) * 1e9)) {
    Tick();
  }
  EXPECT_EQ(LastWheel(1), 0.0);
  EXPECT_EQ(LastWheel(2), 0.0);
  EXPECT_EQ(Status().state, msg::AgentState::kIdle);
}

TEST_F(AgentTest, ExpiredCommandIsRejectedCountedAndFlagged) {
  StartAndWaitReady();
  msg::RobotCommand c = Command(1, 0.2, 0.0);
  c.created_at_ns -= 800 * kMs;
  c.expires_ns -= 600 * kMs;  // 100 ms ago
  agent_.OnCommand(c, now_);
  RunFor(0.1);
  EXPECT_EQ(agent_.counters().rejected_expired, 1u);
  EXPECT_EQ(Status().commands.expired, 1u) << "the status carries the counts";
  EXPECT_EQ(LastWheel(1), 0.0);
  EXPECT_NE(Status().fault_bits & msg::kFaultBadCommand, 0u);
  EXPECT_NE(log_.find("rejected command 1: expired 100.0 ms ago"), std::string::npos) << log_;
  RunFor(1.0);
  EXPECT_EQ(Status().fault_bits & msg::kFaultBadCommand, 0u) << "the flag clears after 1 s";
}

TEST_F(AgentTest, CommandNotNewerThanTheLastIsRejected) {
  StartAndWaitReady();
  agent_.OnCommand(Command(5, 0.1, 0.0), now_);
  agent_.OnCommand(Command(5, 0.2, 0.0), now_);
  agent_.OnCommand(Command(4, 0.2, 0.0), now_);
  EXPECT_EQ(agent_.counters().rejected_sequence, 2u);
  EXPECT_EQ(Status().commands.out_of_sequence, 2u);
  EXPECT_EQ(Status().commands.accepted, 1u);
  EXPECT_EQ(Status().last_command_sequence, 5u);
  Tick();
  EXPECT_NE(log_.find("rejected command 5: sequence 5 is not after 5"), std::string::npos) << log_;
  EXPECT_EQ(log_.find("sequence 4"), std::string::npos) << "throttled: " << log_;
  RunFor(1.0);
  agent_.OnCommand(Command(3, 0.2, 0.0), now_);
  Tick();
  EXPECT_NE(log_.find("rejected command 3: sequence 3 is not after 5 (and 1 more like it in the "
                      "last second)"),
            std::string::npos)
      << log_;
}

TEST_F(AgentTest, NonFiniteCommandIsRejectedAndTheMotorsStaySafe) {
  StartAndWaitReady();
  Drive(0.1, 0.0, 0.5);
  const double before = LastWheel(1);
  agent_.OnCommand(Command(++seq_, std::nan(""), 0.0), now_);
  agent_.OnCommand(Command(++seq_, 0.1, std::numeric_limits<double>::infinity()), now_);
  Tick();
  EXPECT_EQ(agent_.counters().rejected_malformed, 2u);
  EXPECT_EQ(Status().commands.malformed, 2u);
  EXPECT_DOUBLE_EQ(LastWheel(1), before);
  for (const Sent& s : sent_) {
    if (const auto v = od::DecodeSetInputVel(s.frame)) {
      ASSERT_TRUE(std::isfinite(v->vel_rev_s));
    }
  }
  EXPECT_NE(Status().fault_bits & msg::kFaultBadCommand, 0u);
  EXPECT_NE(log_.find("twist.linear_mps is not finite"), std::string::npos) << log_;
  RunFor(0.6);
  EXPECT_EQ(LastWheel(1), 0.0) << "a stream of bad commands stops the robot";
}

TEST_F(AgentTest, OutOfRangeCommandIsRejectedWithTheLimitNamed) {
  StartAndWaitReady();
  agent_.OnCommand(Command(1, 0.0, 2.5), now_);
  Tick();
  EXPECT_EQ(agent_.counters().rejected_out_of_range, 1u);
  EXPECT_EQ(Status().commands.out_of_range, 1u);
  EXPECT_NE(log_.find("rejected command 1: twist.angular_radps 2.500 is outside +-1.820 "
                      "(max_angular_radps)"),
            std::string::npos)
      << log_;
  EXPECT_EQ(LastWheel(2), 0.0);
}

TEST_F(AgentTest, CommandsForOtherRobotsAreIgnored) {
  StartAndWaitReady();
  msg::RobotCommand c = Command(1, 0.2, 0.0);
  c.robot_id = 2;
  agent_.OnCommand(c, now_);
  Tick();
  EXPECT_EQ(agent_.counters().other_robot, 1u);
  EXPECT_EQ(Status().commands.other_robot, 1u);
  EXPECT_EQ(Status().fault_bits, 0u);
  EXPECT_EQ(LastWheel(1), 0.0);
}

TEST_F(AgentTest, SilentControllerIsAFaultThatStopsTheOtherWheel) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.5);
  axes_[0].SetSilent(true);
  const int64_t silent_at = now_;
  for (int i = 0; i < 25 && Status().state != msg::AgentState::kFault; ++i) {
    agent_.OnCommand(Command(++seq_, 0.2, 0.0), now_);
    Tick();
  }
  ASSERT_EQ(Status().state, msg::AgentState::kFault) << log_;
  // The last heartbeat came up to one heartbeat period (0.1 s) before the silence began.
  EXPECT_LE(now_ - silent_at,
            static_cast<int64_t>((robot_.agent.heartbeat_timeout_s + 0.02) * 1e9));
  EXPECT_NE(Status().fault_bits & msg::kFaultLeftSilent, 0u);
  EXPECT_TRUE(SentSince(silent_at, od::EncodeEstop(1)));
  EXPECT_EQ(LastWheel(2), 0.0);
  Drive(0.2, 0.0, 0.5);
  EXPECT_EQ(LastWheel(2), 0.0) << "the fault latches";
  EXPECT_NE(log_.find("FAULT: left motor controller (node 1) silent for"), std::string::npos)
      << log_;
}

// The reader thread starved for 0.5 s (more than heartbeat_timeout_s 0.3 s) while the
// controllers kept talking: the agent is behind, the controllers are not silent.
TEST_F(AgentTest, AReaderThatIsBehindIsNotTakenForASilentController) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.5);
  std::vector<std::pair<can::CanFrame, int64_t>> unread;
  for (int i = 0; i < 25; ++i) TickWithoutReading(&unread);
  EXPECT_EQ(Status().fault_bits, 0u) << log_;
  for (const auto& [frame, arrived] : unread) agent_.OnFrame(frame, arrived);  // catching up
  agent_.OnBusDrained(now_);
  Drive(0.2, 0.0, 0.2);
  EXPECT_EQ(Status().fault_bits, 0u) << log_;
  EXPECT_EQ(Status().state, msg::AgentState::kActive) << log_;
  EXPECT_GT(LastWheel(1), 0.0);
}

// Once the reader has drained its queue, a controller that really was quiet is a fault, timed
// from its last frame's arrival, not from when the reader got round to it.
TEST_F(AgentTest, SilenceSeenOnceTheReaderCatchesUpCountsFromTheLastFrameHeard) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.5);
  axes_[0].SetSilent(true);
  const int64_t silent_at = now_;
  std::vector<std::pair<can::CanFrame, int64_t>> unread;
  for (int i = 0; i < 20; ++i) TickWithoutReading(&unread);
  EXPECT_EQ(Status().fault_bits, 0u) << "not judged before the reader caught up";
  for (const auto& [frame, arrived] : unread) agent_.OnFrame(frame, arrived);
  agent_.OnBusDrained(now_);
  agent_.OnCommand(Command(++seq_, 0.2, 0.0), now_);
  StepAndRecord();
  EXPECT_NE(Status().fault_bits & msg::kFaultLeftSilent, 0u) << log_;
  EXPECT_EQ(Status().fault_bits & msg::kFaultRightSilent, 0u) << log_;
  EXPECT_TRUE(SentSince(silent_at, od::EncodeEstop(1)));
  EXPECT_NE(log_.find("FAULT: left motor controller (node 1) silent for 0.4"), std::string::npos)
      << log_;
}

// A reader that never catches up could hide a silent controller for ever: after max(1 s,
// 3 x heartbeat_timeout_s) that is a fault of its own.
TEST_F(AgentTest, AReaderStuckForASecondIsAFault) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.5);
  std::vector<std::pair<can::CanFrame, int64_t>> unread;
  for (int i = 0; i < 49; ++i) TickWithoutReading(&unread);
  EXPECT_EQ(Status().fault_bits, 0u) << log_;
  for (int i = 0; i < 3; ++i) TickWithoutReading(&unread);
  EXPECT_NE(Status().fault_bits & msg::kFaultCanBus, 0u) << log_;
  EXPECT_EQ(LastWheel(1), 0.0);
  EXPECT_EQ(LastWheel(2), 0.0);
  EXPECT_NE(log_.find("FAULT: the CAN reader has not caught up with the bus for 1.0"),
            std::string::npos)
      << log_;
}

TEST_F(AgentTest, ControllerErrorIsAFault) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.3);
  axes_[1].SetAxisError(0x40);
  Drive(0.2, 0.0, 0.2);
  EXPECT_EQ(Status().state, msg::AgentState::kFault);
  EXPECT_NE(Status().fault_bits & msg::kFaultRightMotor, 0u);
  EXPECT_EQ(LastWheel(1), 0.0);
  EXPECT_NE(log_.find("FAULT: right motor controller (node 2) reports axis error 0x00000040"),
            std::string::npos)
      << log_;
}

TEST_F(AgentTest, NoCommandForIdleTimeoutIdlesTheAxesAndAFreshOneReenablesThem) {
  StartAndWaitReady();
  Drive(0.1, 0.0, 0.2);
  const int64_t last = now_;
  RunFor(robot_.agent.idle_timeout_s - 0.1);
  EXPECT_EQ(axes_[0].axis_state(), od::AxisState::kClosedLoopControl);
  RunFor(0.2);
  EXPECT_TRUE(SentSince(last, od::EncodeSetAxisState(1, od::AxisState::kIdle)));
  EXPECT_EQ(axes_[0].axis_state(), od::AxisState::kIdle);
  EXPECT_EQ(axes_[1].axis_state(), od::AxisState::kIdle);
  EXPECT_EQ(Status().state, msg::AgentState::kIdle);
  const int64_t again = now_;
  Drive(0.1, 0.0, 0.5);  // sequence carries on; a restarted planner could begin at 1 too
  EXPECT_TRUE(SentSince(again, od::EncodeSetAxisState(1, od::AxisState::kClosedLoopControl)));
  EXPECT_EQ(Status().state, msg::AgentState::kActive) << log_;
  EXPECT_GT(LastWheel(1), 0.0);
}

TEST_F(AgentTest, LostPlannerIsHandledAsAStaleCommand) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.5);
  agent_.OnPlannerLiveliness(0, now_);
  const double before = LastWheel(1);
  Tick();
  EXPECT_LT(LastWheel(1), before);
  EXPECT_NE(Status().fault_bits & msg::kFaultCommandStale, 0u);
  agent_.OnCommand(Command(1, 0.2, 0.0), now_);  // a restarted planner starts at 1 again
  EXPECT_EQ(agent_.counters().rejected_sequence, 0u);
}

TEST_F(AgentTest, StopSendsZeroSpeedThenIdle) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.3);
  const size_t before = sent_.size();
  agent_.Stop(now_);
  Tick();
  ASSERT_GE(sent_.size(), before + 4);
  EXPECT_EQ(sent_[before].frame, od::EncodeSetInputVel(1, {0.0f, 0.0f}));
  EXPECT_EQ(sent_[before + 1].frame, od::EncodeSetAxisState(1, od::AxisState::kIdle));
  EXPECT_EQ(Status().state, msg::AgentState::kStopping);
}

TEST_F(AgentTest, FullTransmitQueueIsCountedNotFatal) {
  StartAndWaitReady();
  hub_.SetBackPressure(true);
  Drive(0.1, 0.0, 0.1);
  EXPECT_GT(agent_.counters().send_back_pressure, 0u);
  hub_.SetBackPressure(false);
  Drive(0.1, 0.0, 0.2);
  EXPECT_GT(LastWheel(1), 0.0);
}

TEST_F(AgentTest, ErrorFramesAreFlaggedAndBusOffIsAFault) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 0.3);
  can::CanFrame lost;
  lost.error = true;
  lost.id = 0x02;  // CAN_ERR_LOSTARB
  lost.len = 8;
  agent_.OnFrame(lost, now_);
  Drive(0.2, 0.0, 0.1);
  EXPECT_NE(Status().fault_bits & msg::kFaultCanBus, 0u);
  EXPECT_EQ(Status().state, msg::AgentState::kActive) << "a lost arbitration is not a fault";
  EXPECT_NE(log_.find("CAN error frame: lost arbitration"), std::string::npos) << log_;
  can::CanFrame bus_off = lost;
  bus_off.id = 0x40;  // CAN_ERR_BUSOFF
  agent_.OnFrame(bus_off, now_);
  Drive(0.2, 0.0, 0.1);
  EXPECT_EQ(Status().state, msg::AgentState::kFault);
  EXPECT_EQ(LastWheel(1), 0.0);
  EXPECT_EQ(agent_.counters().bus_error_frames, 2u);
}

TEST_F(AgentTest, FramesOutsideItsFiltersAreCountedAsForeign) {
  StartAndWaitReady();
  const uint64_t heard = agent_.counters().frames_heard;
  can::CanFrame flood;
  flood.id = 0x7FF;  // node 63: no controller of this robot
  flood.len = 8;
  agent_.OnFrame(flood, now_);
  can::CanFrame own;
  own.id = (1u << 5) | 0x01;  // its left controller's heartbeat (node 1)
  own.len = 8;
  agent_.OnFrame(own, now_);
  EXPECT_EQ(agent_.counters().frames_heard, heard + 2);
  EXPECT_EQ(agent_.counters().foreign_frames, 1u) << "only the frame of node 63 is foreign";
}

// ---- issue 19: nothing unsafe reaches a wheel ----

bool AllSetpointsFinite(const std::vector<Sent>& sent, float limit_rev_s) {
  for (const Sent& s : sent) {
    if (const auto v = od::DecodeSetInputVel(s.frame)) {
      if (!std::isfinite(v->vel_rev_s) || std::abs(v->vel_rev_s) > limit_rev_s) return false;
    }
  }
  return true;
}

RobotConfig HugeGearRobot() {
  RobotConfig r = Robot();
  r.gear_ratio = 1e39;  // what no Validate saw: the agent must still refuse the setpoint
  return r;
}

class AgentWithUnvalidatedConfigTest : public AgentTest {
 protected:
  AgentWithUnvalidatedConfigTest() : AgentTest(HugeGearRobot()) {}
};

// D1: 0.16 m/s with gear_ratio 1e39 used to put +-inf Set_Input_Vel frames on the bus.
TEST_F(AgentWithUnvalidatedConfigTest, NonFiniteSetpointIsRefusedStopsAndFaults) {
  StartAndWaitReady();
  Drive(0.16, 0.0, 0.2);
  EXPECT_TRUE(AllSetpointsFinite(sent_, 0.0f)) << "only zero speed may reach the wheels";
  EXPECT_EQ(Status().state, msg::AgentState::kFault);
  EXPECT_NE(Status().fault_bits & msg::kFaultUnsafeSetpoint, 0u);
  EXPECT_GE(agent_.counters().unsafe_setpoints, 1u);
  EXPECT_NE(log_.find("FAULT: refused wheel setpoints"), std::string::npos) << log_;
  std::string error;
  EXPECT_TRUE(agent_.SteadyStateFrames({0.1, 0.0}, &error).empty());
  EXPECT_NE(error.find("not finite or beyond max_wheel_speed_radps"), std::string::npos) << error;
}

// D2: one NaN Get_Encoder_Estimates latched the odometry to NaN for good.
TEST_F(AgentTest, NonFiniteEncoderFrameIsDroppedCountedAndNeverLatched) {
  StartAndWaitReady();
  Drive(0.1, 0.0, 0.2);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  peer_bus_->Send(od::EncodeEncoderEstimates(1, {nan, 0.0f}));
  peer_bus_->Send(od::EncodeEncoderEstimates(2, {0.0f, std::numeric_limits<float>::infinity()}));
  Drive(0.1, 0.0, 0.2);
  EXPECT_EQ(msg::CheckRobotStatus(Status()), "");
  EXPECT_EQ(agent_.counters().nonfinite_inputs, 2u);
  EXPECT_EQ(Status().state, msg::AgentState::kActive);
  EXPECT_GT(Status().odom_pose.x_m, 0.0) << "odometry goes on from the finite frames";
}

// D3: created_at INT64_MIN, expiry INT64_MIN + 1 overflowed the "expired ... ago" arithmetic.
TEST_F(AgentTest, CommandWithExtremeStampsIsRejectedAsExpiredWithoutOverflow) {
  StartAndWaitReady();
  msg::RobotCommand c = Command(1, 0.1, 0.0);
  c.created_at_ns = std::numeric_limits<int64_t>::min();
  c.expires_ns = c.created_at_ns + 1;
  agent_.OnCommand(c, now_);
  Tick();
  EXPECT_EQ(agent_.counters().rejected_expired, 1u);
  const size_t at = log_.find("rejected command 1: expired ");
  ASSERT_NE(at, std::string::npos) << log_;
  const double ms = std::strtod(log_.c_str() + at + 28, nullptr);
  EXPECT_GT(ms, 1e12) << "expired about 1.1e13 ms ago, not a negative time: " << log_;
}

}  // namespace
}  // namespace haul::agent
