#pragma once
// ODrive "CAN Simple" frames (reference: /work/shared/reference/odrive-cansimple.dbc, from
// odriverobotics/ODrive tools/odrive-cansimple.dbc). Both sides: the agent encodes commands
// and decodes feedback; a simulator or test peer playing the controller does the reverse.
//
// Arbitration id = node_id << 5 | cmd_id (11-bit standard frames), node ids 0..63. Payloads
// are little-endian; speeds are float32 in motor rev/s, positions float32 in motor rev,
// torques float32 in Nm, enumerations uint32.
//
// Decoders return std::nullopt when the frame is not that message (wrong cmd id, RTR, error
// frame or too short); they never throw.

#include <cstdint>
#include <optional>

#include "haul/can/can_bus.h"

namespace haul::can::odrive {

enum class CmdId : uint32_t {
  kEstop = 0x002,  // not in the DBC (zero-length frame in ODrive firmware 0.5.x)
  kHeartbeat = 0x001,
  kSetAxisState = 0x007,
  kGetEncoderEstimates = 0x009,
  kSetControllerMode = 0x00B,
  kSetInputVel = 0x00D,
  kClearErrors = 0x018,  // not in the DBC (zero-length frame in ODrive firmware 0.5.x)
};

// Axis error bits (ODrive firmware 0.5.x AXIS_ERROR_*) that haul sets or reads by name.
inline constexpr uint32_t kAxisErrorWatchdogTimerExpired = 0x800;  // axis.config.watchdog_timeout
inline constexpr uint32_t kAxisErrorEstopRequested = 0x4000;       // an Estop was received

enum class AxisState : uint32_t {
  kUndefined = 0,
  kIdle = 1,
  kStartupSequence = 2,
  kFullCalibrationSequence = 3,
  kMotorCalibration = 4,
  kEncoderIndexSearch = 6,
  kEncoderOffsetCalibration = 7,
  kClosedLoopControl = 8,
};
// "idle", "closed_loop_control", ...; "unnamed state" for a value without a name.
const char* ToString(AxisState state);

enum class ControlMode : uint32_t { kVoltage = 0, kTorque = 1, kVelocity = 2, kPosition = 3 };
enum class InputMode : uint32_t { kInactive = 0, kPassthrough = 1, kVelRamp = 2 };

inline constexpr uint32_t kMaxNodeId = 63;
inline constexpr uint32_t ArbitrationId(uint32_t node_id, CmdId cmd) {
  return (node_id & kMaxNodeId) << 5 | static_cast<uint32_t>(cmd);
}
inline constexpr uint32_t NodeOf(uint32_t arbitration_id) { return arbitration_id >> 5 & 0x3F; }
inline constexpr uint32_t CmdOf(uint32_t arbitration_id) { return arbitration_id & 0x1F; }
// Receive filter for every message of one node.
inline CanFilter NodeFilter(uint32_t node_id) { return {ArbitrationId(node_id, CmdId{0}), 0x7E0}; }

// The DBC has Axis_State as uint32 at bit 32. Firmware 0.5.x puts the state in byte 4 alone and
// motor, encoder and controller flags in bytes 5..7 (the controller's trajectory-done bit is
// usually set), so the state is read from byte 4 and bytes 5..7 are kept as `flags`: a frame in
// the DBC's layout decodes the same, and a real 0.5.x controller is not mistaken for one in an
// unknown state.
struct Heartbeat {
  uint32_t axis_error = 0;  // ODrive axis error bits; 0: none
  AxisState axis_state = AxisState::kUndefined;
  uint32_t flags = 0;  // bytes 5..7, byte 5 lowest; 0 in the DBC's layout
};

struct EncoderEstimates {
  float pos_rev = 0.0f;    // motor turns
  float vel_rev_s = 0.0f;  // motor turns per second
};

struct ControllerMode {
  ControlMode control_mode = ControlMode::kVelocity;
  InputMode input_mode = InputMode::kVelRamp;
};

struct InputVel {
  float vel_rev_s = 0.0f;     // motor turns per second
  float torque_ff_nm = 0.0f;  // feed-forward torque
};

// Host -> controller.
CanFrame EncodeSetAxisState(uint32_t node_id, AxisState state);
CanFrame EncodeSetControllerMode(uint32_t node_id, const ControllerMode& mode);
CanFrame EncodeSetInputVel(uint32_t node_id, const InputVel& input);
CanFrame EncodeEstop(uint32_t node_id);
CanFrame EncodeClearErrors(uint32_t node_id);
std::optional<AxisState> DecodeSetAxisState(const CanFrame& frame);
std::optional<ControllerMode> DecodeSetControllerMode(const CanFrame& frame);
std::optional<InputVel> DecodeSetInputVel(const CanFrame& frame);
bool IsEstop(const CanFrame& frame);
bool IsClearErrors(const CanFrame& frame);

// Controller -> host (cyclic).
CanFrame EncodeHeartbeat(uint32_t node_id, const Heartbeat& heartbeat);
CanFrame EncodeEncoderEstimates(uint32_t node_id, const EncoderEstimates& estimates);
std::optional<Heartbeat> DecodeHeartbeat(const CanFrame& frame);
std::optional<EncoderEstimates> DecodeEncoderEstimates(const CanFrame& frame);

}  // namespace haul::can::odrive
