#include "haul/can/odrive_can_simple.h"

#include <cstring>

namespace haul::can::odrive {
namespace {

void PutU32(CanFrame* f, int offset, uint32_t v) {
  for (int i = 0; i < 4; ++i) f->data[offset + i] = static_cast<uint8_t>(v >> (8 * i));
}
void PutF32(CanFrame* f, int offset, float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  PutU32(f, offset, bits);
}
uint32_t GetU32(const CanFrame& f, int offset) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(f.data[offset + i]) << (8 * i);
  return v;
}
float GetF32(const CanFrame& f, int offset) {
  const uint32_t bits = GetU32(f, offset);
  float v;
  std::memcpy(&v, &bits, sizeof(v));
  return v;
}

CanFrame Frame(uint32_t node_id, CmdId cmd, uint8_t len) {
  CanFrame f;
  f.id = ArbitrationId(node_id, cmd);
  f.len = len;
  return f;
}
CanFrame TwoWords(uint32_t node_id, CmdId cmd, uint32_t low, uint32_t high) {
  CanFrame f = Frame(node_id, cmd, 8);
  PutU32(&f, 0, low);
  PutU32(&f, 4, high);
  return f;
}
bool Is(const CanFrame& f, CmdId cmd, uint8_t min_len) {
  return !f.error && !f.remote && !f.extended && CmdOf(f.id) == static_cast<uint32_t>(cmd) &&
         f.len >= min_len;
}

}  // namespace

const char* ToString(AxisState state) {
  switch (state) {
    case AxisState::kUndefined:
      return "undefined";
    case AxisState::kIdle:
      return "idle";
    case AxisState::kStartupSequence:
      return "startup_sequence";
    case AxisState::kFullCalibrationSequence:
      return "full_calibration_sequence";
    case AxisState::kMotorCalibration:
      return "motor_calibration";
    case AxisState::kEncoderIndexSearch:
      return "encoder_index_search";
    case AxisState::kEncoderOffsetCalibration:
      return "encoder_offset_calibration";
    case AxisState::kClosedLoopControl:
      return "closed_loop_control";
  }
  return "unnamed state";
}

CanFrame EncodeSetAxisState(uint32_t node_id, AxisState state) {
  CanFrame f = Frame(node_id, CmdId::kSetAxisState, 8);  // Axis_Requested_State : 0|32
  PutU32(&f, 0, static_cast<uint32_t>(state));
  return f;
}

CanFrame EncodeSetControllerMode(uint32_t node_id, const ControllerMode& mode) {
  // Control_Mode : 0|32, Input_Mode : 32|32
  return TwoWords(node_id, CmdId::kSetControllerMode, static_cast<uint32_t>(mode.control_mode),
                  static_cast<uint32_t>(mode.input_mode));
}

CanFrame EncodeSetInputVel(uint32_t node_id, const InputVel& input) {
  CanFrame f = Frame(node_id, CmdId::kSetInputVel, 8);  // Input_Vel : 0|32, Torque_FF : 32|32
  PutF32(&f, 0, input.vel_rev_s);
  PutF32(&f, 4, input.torque_ff_nm);
  return f;
}

CanFrame EncodeEstop(uint32_t node_id) { return Frame(node_id, CmdId::kEstop, 0); }
CanFrame EncodeClearErrors(uint32_t node_id) { return Frame(node_id, CmdId::kClearErrors, 0); }

std::optional<AxisState> DecodeSetAxisState(const CanFrame& f) {
  if (!Is(f, CmdId::kSetAxisState, 4)) return std::nullopt;
  return static_cast<AxisState>(GetU32(f, 0));
}

std::optional<ControllerMode> DecodeSetControllerMode(const CanFrame& f) {
  if (!Is(f, CmdId::kSetControllerMode, 8)) return std::nullopt;
  return ControllerMode{static_cast<ControlMode>(GetU32(f, 0)),
                        static_cast<InputMode>(GetU32(f, 4))};
}

std::optional<InputVel> DecodeSetInputVel(const CanFrame& f) {
  if (!Is(f, CmdId::kSetInputVel, 8)) return std::nullopt;
  return InputVel{GetF32(f, 0), GetF32(f, 4)};
}

bool IsEstop(const CanFrame& f) { return Is(f, CmdId::kEstop, 0); }
bool IsClearErrors(const CanFrame& f) { return Is(f, CmdId::kClearErrors, 0); }

CanFrame EncodeHeartbeat(uint32_t node_id, const Heartbeat& h) {
  // Axis_Error : 0|32, Axis_State : 32|32 (with 0.5.x's flag bytes above the state byte)
  return TwoWords(node_id, CmdId::kHeartbeat, h.axis_error,
                  (static_cast<uint32_t>(h.axis_state) & 0xFF) | h.flags << 8);
}

CanFrame EncodeEncoderEstimates(uint32_t node_id, const EncoderEstimates& e) {
  CanFrame f = Frame(node_id, CmdId::kGetEncoderEstimates, 8);  // Pos : 0|32, Vel : 32|32
  PutF32(&f, 0, e.pos_rev);
  PutF32(&f, 4, e.vel_rev_s);
  return f;
}

std::optional<Heartbeat> DecodeHeartbeat(const CanFrame& f) {
  if (!Is(f, CmdId::kHeartbeat, 8)) return std::nullopt;
  const uint32_t high = GetU32(f, 4);
  return Heartbeat{GetU32(f, 0), static_cast<AxisState>(high & 0xFF), high >> 8};
}

std::optional<EncoderEstimates> DecodeEncoderEstimates(const CanFrame& f) {
  if (!Is(f, CmdId::kGetEncoderEstimates, 8)) return std::nullopt;
  return EncoderEstimates{GetF32(f, 0), GetF32(f, 4)};
}

}  // namespace haul::can::odrive
