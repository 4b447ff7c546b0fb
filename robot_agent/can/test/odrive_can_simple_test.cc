// Every frame the agent sends or parses, byte for byte against the DBC's layout
// (/work/shared/reference/odrive-cansimple.dbc), plus round trips at seeded random values.
#include "haul/can/odrive_can_simple.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace haul::can::odrive {
namespace {

CanFrame Bytes(uint32_t id, std::vector<uint8_t> data) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(data.size());
  std::copy(data.begin(), data.end(), f.data.begin());
  return f;
}

TEST(CanSimpleCodec, GoldenSetInputVelIsLittleEndianFloat32) {
  // node 1, Set_Input_Vel (13): id 1 << 5 | 13 = 0x02D; Input_Vel 0|32 = -2.5f, Torque_FF 32|32
  // = 0.25f.
  const CanFrame f = EncodeSetInputVel(1, {-2.5f, 0.25f});
  EXPECT_EQ(f, Bytes(0x02D, {0x00, 0x00, 0x20, 0xC0, 0x00, 0x00, 0x80, 0x3E}));
  EXPECT_EQ(ToCandump(f), "02D#000020C00000803E");
  const auto back = DecodeSetInputVel(f);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->vel_rev_s, -2.5f);
  EXPECT_EQ(back->torque_ff_nm, 0.25f);
}

TEST(CanSimpleCodec, ArbitrationIdIsNodeShiftedFiveOrCmd) {
  EXPECT_EQ(ArbitrationId(0, CmdId::kHeartbeat), 0x001u);
  EXPECT_EQ(ArbitrationId(63, CmdId::kSetInputVel), 0x7EDu);
  EXPECT_EQ(NodeOf(0x7ED), 63u);
  EXPECT_EQ(CmdOf(0x7ED), 13u);
  const CanFilter node5 = NodeFilter(5);
  EXPECT_EQ(0x0A1u & node5.mask, node5.id & node5.mask);  // node 5 heartbeat passes
  EXPECT_NE(0x0C1u & node5.mask, node5.id & node5.mask);  // node 6 does not
}

TEST(CanSimpleCodec, SetAxisStateIsUint32AtBitZero) {
  EXPECT_EQ(EncodeSetAxisState(2, AxisState::kClosedLoopControl),
            Bytes(0x047, {8, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(EncodeSetAxisState(2, AxisState::kIdle), Bytes(0x047, {1, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(DecodeSetAxisState(Bytes(0x047, {8, 0, 0, 0, 0, 0, 0, 0})),
            AxisState::kClosedLoopControl);
}

TEST(CanSimpleCodec, SetControllerModeHasControlModeLowInputModeHigh) {
  // Control_Mode 0|32 = VELOCITY_CONTROL (2), Input_Mode 32|32 = VEL_RAMP (2).
  EXPECT_EQ(EncodeSetControllerMode(1, {ControlMode::kVelocity, InputMode::kVelRamp}),
            Bytes(0x02B, {2, 0, 0, 0, 2, 0, 0, 0}));
  EXPECT_EQ(EncodeSetControllerMode(1, {ControlMode::kTorque, InputMode::kPassthrough}),
            Bytes(0x02B, {1, 0, 0, 0, 1, 0, 0, 0}));
}

TEST(CanSimpleCodec, HeartbeatHasAxisErrorLowAxisStateHigh) {
  // Axis_Error 0|32, Axis_State 32|32.
  const CanFrame f = Bytes(0x021, {0x40, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00});
  const auto hb = DecodeHeartbeat(f);
  ASSERT_TRUE(hb.has_value());
  EXPECT_EQ(hb->axis_error, 0x01000040u);
  EXPECT_EQ(hb->axis_state, AxisState::kClosedLoopControl);
  EXPECT_EQ(EncodeHeartbeat(1, {0x01000040u, AxisState::kClosedLoopControl}), f);
}

TEST(CanSimpleCodec, HeartbeatWithFirmware05FlagBytesKeepsTheState) {
  // Firmware 0.5.x: byte 4 state, byte 5 motor flags, 6 encoder flags, 7 controller flags
  // (0x80: trajectory done).
  const CanFrame f = Bytes(0x021, {0, 0, 0, 0, 0x08, 0x00, 0x00, 0x80});
  const auto hb = DecodeHeartbeat(f);
  ASSERT_TRUE(hb.has_value());
  EXPECT_EQ(hb->axis_state, AxisState::kClosedLoopControl);
  EXPECT_EQ(hb->flags, 0x800000u);
  EXPECT_EQ(EncodeHeartbeat(1, *hb), f);
}

TEST(CanSimpleCodec, EncoderEstimatesHavePositionLowVelocityHigh) {
  // Pos_Estimate 0|32 float = 1.5f (0x3FC00000), Vel_Estimate 32|32 float = -0.5f (0xBF000000).
  const CanFrame f = Bytes(0x049, {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0x00, 0xBF});
  const auto e = DecodeEncoderEstimates(f);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->pos_rev, 1.5f);
  EXPECT_EQ(e->vel_rev_s, -0.5f);
  EXPECT_EQ(EncodeEncoderEstimates(2, {1.5f, -0.5f}), f);
}

TEST(CanSimpleCodec, EstopAndClearErrorsAreEmptyFrames) {
  EXPECT_EQ(EncodeEstop(1), Bytes(0x022, {}));
  EXPECT_EQ(EncodeClearErrors(1), Bytes(0x038, {}));
  EXPECT_TRUE(IsEstop(Bytes(0x022, {})));
  EXPECT_FALSE(IsEstop(Bytes(0x021, {})));
}

TEST(CanSimpleCodec, DecodersRefuseOtherMessagesShortRemoteAndErrorFrames) {
  CanFrame hb = EncodeHeartbeat(1, {0, AxisState::kIdle});
  EXPECT_FALSE(DecodeEncoderEstimates(hb).has_value());
  CanFrame short_hb = hb;
  short_hb.len = 7;
  EXPECT_FALSE(DecodeHeartbeat(short_hb).has_value());
  CanFrame remote = hb;
  remote.remote = true;
  EXPECT_FALSE(DecodeHeartbeat(remote).has_value());
  CanFrame error = hb;
  error.error = true;
  EXPECT_FALSE(DecodeHeartbeat(error).has_value());
}

TEST(CanSimpleCodec, RoundTripsAtSeededRandomValues) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<float> speed(-100.0f, 100.0f);
  std::uniform_int_distribution<uint32_t> word;
  std::uniform_int_distribution<uint32_t> node(0, 63);
  for (int i = 0; i < 2000; ++i) {
    const uint32_t n = node(rng);
    const InputVel in{speed(rng), speed(rng)};
    const auto vel = DecodeSetInputVel(EncodeSetInputVel(n, in));
    ASSERT_TRUE(vel.has_value());
    EXPECT_EQ(std::memcmp(&*vel, &in, sizeof(in)), 0);
    const Heartbeat hb{word(rng), static_cast<AxisState>(word(rng) % 9), word(rng) >> 8};
    const auto hb_back = DecodeHeartbeat(EncodeHeartbeat(n, hb));
    ASSERT_TRUE(hb_back.has_value());
    EXPECT_EQ(hb_back->axis_error, hb.axis_error);
    EXPECT_EQ(hb_back->axis_state, hb.axis_state);
    EXPECT_EQ(hb_back->flags, hb.flags);
    const EncoderEstimates enc{speed(rng), speed(rng)};
    const auto enc_back = DecodeEncoderEstimates(EncodeEncoderEstimates(n, enc));
    ASSERT_TRUE(enc_back.has_value());
    EXPECT_EQ(enc_back->pos_rev, enc.pos_rev);
    EXPECT_EQ(enc_back->vel_rev_s, enc.vel_rev_s);
    const ControllerMode mode{static_cast<ControlMode>(word(rng) % 4),
                              static_cast<InputMode>(word(rng) % 3)};
    const auto mode_back = DecodeSetControllerMode(EncodeSetControllerMode(n, mode));
    ASSERT_TRUE(mode_back.has_value());
    EXPECT_EQ(mode_back->control_mode, mode.control_mode);
    EXPECT_EQ(mode_back->input_mode, mode.input_mode);
    EXPECT_EQ(NodeOf(EncodeSetInputVel(n, in).id), n);
  }
}

TEST(CanSimpleCodec, CandumpTextRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 500; ++i) {
    CanFrame f;
    f.id = static_cast<uint32_t>(byte(rng) << 3 | (byte(rng) & 7));
    f.len = static_cast<uint8_t>(i % 9);
    for (auto& b : f.data) b = static_cast<uint8_t>(byte(rng));
    CanFrame back;
    std::string error;
    ASSERT_TRUE(FromCandump(ToCandump(f), &back, &error)) << error;
    EXPECT_EQ(back, f) << ToCandump(f);
  }
  CanFrame unused;
  std::string error;
  EXPECT_FALSE(FromCandump("02D#0G", &unused, &error));
  EXPECT_EQ(error, "bad hex digit in data of '02D#0G'");
  EXPECT_FALSE(FromCandump("02D#123", &unused, &error));
  EXPECT_EQ(error, "expected 0..8 bytes as hex pairs after '#', got '123'");
  EXPECT_EQ(CandumpLogLine(0.0, "can0", EncodeSetInputVel(1, {-2.5f, 0.25f})),
            "(0.000000) can0 02D#000020C00000803E");
}

}  // namespace
}  // namespace haul::can::odrive
