#pragma once
// The robot agent's logic, free of threads, DDS and real time: commands and CAN frames go in,
// CAN frames go out on the bus it is given, and a status comes back. Time is whatever `now_ns`
// the caller passes (monotonic ns); command expiry is judged on the wall clock passed in, since
// RobotCommand::expires_ns is a wall-clock stamp from another machine.
//
//   haul::agent::Agent agent(robot, bus, wall_clock);
//   agent.Start(now);                           // Set_Controller_Mode, CLOSED_LOOP_CONTROL
//   agent.OnCommand(command, now);              // from the DDS reader (any thread)
//   agent.OnFrame(frame, arrival);              // from the CAN reader (any thread)
//   agent.OnBusDrained(drained);                // from the CAN reader, when its queue is empty
//   agent.Step(now);                            // once per control period, and on a command
//
// What it guarantees (robot_agent/README.md has the whole contract):
// - A command is used only when it is for this robot, finite, within max_linear_mps and
//   max_angular_radps, not expired, and newer (sequence_number) than the last one used.
//   Anything else is counted, logged (throttled) and flagged in RobotStatus (FAULT_BAD_COMMAND
//   for a second); the previous command keeps ageing, so a stream of bad commands stops the robot.
// - Wheel speeds are limited to max_wheel_speed_radps (curvature kept) and their change to
//   agent.max_wheel_accel_radps2.
// - No fresh command for cmd_timeout_s (or a lost planner): both wheels ramp to zero within
//   agent.stop_ramp_s (curvature kept). No command for agent.idle_timeout_s: axes to idle; the
//   next fresh command re-enables them (bounded by agent.start_timeout_s).
// - A controller that stays silent for agent.heartbeat_timeout_s, reports an error or leaves
//   closed-loop control is a fault: it gets an Estop, the other wheel is commanded to zero and
//   idled after agent.idle_timeout_s. Faults latch until the agent restarts. Silence is judged
//   on the bus's evidence: a frame counts from when it arrived (the time OnFrame is given), and
//   only up to the last time the reader drained its queue (OnBusDrained), so a reader that is
//   behind is never taken for a silent controller. A reader that has not drained for
//   max(1 s, 3 x heartbeat_timeout_s) is itself a fault (FAULT_CAN_BUS).
// - Defence at the wheel, whatever came before: a wheel setpoint that is not finite (also as
//   float32) or beyond max_wheel_speed_radps is never encoded. The agent sends zero on both
//   wheels instead and faults (FAULT_UNSAFE_SETPOINT), counted in unsafe_setpoints. Feedback
//   frames with a NaN or inf position or speed are dropped and counted (nonfinite_inputs);
//   odometry and reported speeds keep the last finite values. Stamps from the network are
//   subtracted without overflow.
// Nothing here throws after construction. All methods are thread-safe.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "haul/robot_agent/diff_drive.h"
#include "haul/robot_agent/motor_driver.h"

namespace haul::agent {

struct AgentCounters {
  uint64_t accepted = 0;
  uint64_t other_robot = 0;         // commands naming another robot: ignored
  uint64_t rejected_malformed = 0;  // non-finite field, unknown mode, bad pivot, bad stamps
  uint64_t rejected_out_of_range = 0;
  uint64_t rejected_expired = 0;
  uint64_t rejected_sequence = 0;  // not newer than the last command used
  uint64_t frames_sent = 0;
  uint64_t send_back_pressure = 0;  // frames dropped by a full CAN queue
  uint64_t send_errors = 0;
  uint64_t bus_error_frames = 0;
  uint64_t frames_heard = 0;    // data frames the bus delivered
  uint64_t foreign_frames = 0;  // of those, frames outside ReceiveFilters (none reach us when
                                // the bus filters, as SocketCAN's can-raw filters do)
  uint64_t deadline_missed = 0;
  uint64_t planner_lost = 0;      // liveliness losses of the command writer
  uint64_t unsafe_setpoints = 0;  // non-finite or over-limit wheel setpoints refused (a fault)
  uint64_t nonfinite_inputs = 0;  // CAN feedback frames dropped for a NaN or inf number
};

// What one Step did.
struct StepReport {
  int64_t command_rx_ns = -1;         // receive time of the newest command first acted on; -1: none
  size_t frames = 0;                  // frames handed to the bus
  uint64_t command_source_frame = 0;  // that command's source_frame_number (latency tracing)
  msg::LatencyStamps command_latency;  // and its hop-by-hop stamps (latency tracing)
};

class Agent {
 public:
  // `robot` must have passed haul::Validate. `bus` and `wall_clock` must outlive the agent.
  // Throws std::invalid_argument naming the field when the protocol cannot drive a node id.
  Agent(const RobotConfig& robot, can::CanBus& bus, const Clock& wall_clock);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // Receive filters for the bus: every frame of the robot's two controllers.
  static std::vector<can::CanFilter> ReceiveFilters(const RobotConfig& robot);
  // Zero speed then idle for both axes, left then right, whatever state they are in: what
  // `haul-agent --stop-motors` sends after the agent died (systemd's ExecStopPost=). Throws
  // std::invalid_argument as the constructor does.
  static std::vector<can::CanFrame> StopFrames(const RobotConfig& robot);

  void Start(int64_t now_ns);
  void OnCommand(const msg::RobotCommand& command, int64_t now_ns);
  // From the command reader's liveliness events: no alive writer is a lost planner, handled as
  // a stale command at once.
  void OnPlannerLiveliness(int alive_writers, int64_t now_ns);
  void OnDeadlineMissed();
  // `arrival_ns`: when the frame reached the bus (can::ReceiveInfo::arrival_ns), monotonic.
  void OnFrame(const can::CanFrame& frame, int64_t arrival_ns);
  // Every frame that arrived by `drained_ns` has been passed to OnFrame (can::ReceiveInfo).
  // Without calls, silence is judged up to Step's `now_ns` (tests that drive time by hand).
  void OnBusDrained(int64_t drained_ns);
  StepReport Step(int64_t now_ns);
  // Shutdown: zero speed, then idle, on every axis not already estopped.
  void Stop(int64_t now_ns);

  msg::RobotStatus Status(int64_t now_ns) const;
  // True once both axes reported closed-loop control after Start.
  bool ready() const;
  // Why the start-up wait failed ("left motor controller (node 1) did not report
  // closed_loop_control within 3 s: no heartbeat heard"); empty while it has not.
  std::string start_error() const;
  AgentCounters counters() const;
  // Messages for the log since the last call (rejections throttled to one per second per kind).
  std::vector<std::string> TakeLog();

  // The frames the agent streams in steady state for `twist` (dry run); `error` is set instead
  // when the twist would be rejected as a command.
  std::vector<can::CanFrame> SteadyStateFrames(const Twist2& twist, std::string* error) const;

  class State;

 private:
  std::unique_ptr<State> state_;
  mutable std::mutex mutex_;
};

}  // namespace haul::agent
