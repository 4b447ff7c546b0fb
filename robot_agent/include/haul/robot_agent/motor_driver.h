#pragma once
// The protocol seam: how the agent talks to one motor-controller axis, whatever the protocol.
// The agent never builds a CAN frame itself; it asks a MotorDriver and sends what comes back.
//
// ODrive CAN Simple is the one protocol so far. Adding CANopen CiA 402 (profile velocity mode)
// means one more MotorDriver: Enable() starts the 402 state machine (controlword shutdown ->
// switch on -> enable operation), Handle() advances it on each statusword (TPDO) and appends the
// next controlword, Velocity() writes the target-velocity RPDO, and feedback() maps "operation
// enabled" to `enabled` and "fault" to `error`. The agent above does not change.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/common/team_config.h"

namespace haul::agent {

// What the agent knows about one axis, from the frames the controller sends.
struct AxisFeedback {
  int64_t last_status_ns = -1;   // last heartbeat/status frame (monotonic ns); -1: never heard
  bool enabled = false;          // the controller reports closed-loop velocity control
  bool error = false;            // the controller reports an error
  std::string state;             // the controller's own state name, for messages ("idle")
  std::string error_text;        // e.g. "axis error 0x00000040"; empty without an error
  int64_t last_encoder_ns = -1;  // last speed/position frame; -1: none yet
  double vel_rev_s = 0.0;        // motor side, controller's sign
  double pos_rev = 0.0;
  // Feedback frames dropped because a number in them was NaN or inf (never latched).
  uint64_t nonfinite_dropped = 0;
};

class MotorDriver {
 public:
  virtual ~MotorDriver() = default;
  MotorDriver() = default;
  MotorDriver(const MotorDriver&) = delete;
  MotorDriver& operator=(const MotorDriver&) = delete;

  virtual uint32_t node_id() const = 0;
  // Receive filters that pass every frame this axis sends.
  virtual std::vector<can::CanFilter> ReceiveFilters() const = 0;
  // Updates feedback from a frame; false when the frame is not from this axis. May append
  // frames to send (a protocol whose enabling is a handshake).
  virtual bool Handle(const can::CanFrame& frame, int64_t now_ns,
                      std::vector<can::CanFrame>* out) = 0;
  // Frames that put the axis into closed-loop velocity control (with the controller's own
  // velocity ramp); success shows later as feedback().enabled.
  virtual void Enable(std::vector<can::CanFrame>* out) = 0;
  // The velocity setpoint, motor side, in rev/s; sent every control period. The agent checks it
  // is finite and within the robot's limit first; a non-finite value that still got here is
  // sent as zero.
  virtual void Velocity(double motor_rev_s, std::vector<can::CanFrame>* out) = 0;
  // Zero speed, then the axis idle (motor unpowered).
  virtual void Disable(std::vector<can::CanFrame>* out) = 0;
  // The controller's emergency stop.
  virtual void Estop(std::vector<can::CanFrame>* out) = 0;
  // When the last status says the controller's only error is its own command watchdog having
  // expired (whoever fed it went silent: a killed agent), appends the frames that clear it and
  // returns true, so a restarted agent can re-arm the axis. Any other error stays latched (false).
  virtual bool ClearWatchdogError(std::vector<can::CanFrame>* out) = 0;
  virtual const AxisFeedback& feedback() const = 0;
};

// Throws std::invalid_argument naming the node id when it is out of the protocol's range.
std::unique_ptr<MotorDriver> MakeMotorDriver(CanProtocol protocol, uint32_t node_id);

}  // namespace haul::agent
