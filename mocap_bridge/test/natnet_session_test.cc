#include "haul/mocap_bridge/natnet_session.h"

#include <gtest/gtest.h>

#include "haul/natnet/natnet_encoder.h"

namespace haul::mocap {
namespace {

const NatNetVersion kV41{4, 1, 0, 0};

FrameOfData Frame(int32_t number, uint16_t params = 0) {
  FrameOfData f;
  f.frame_number = number;
  RigidBodyPose b;
  b.id = 3;
  b.x = 1.5f;
  b.params = 1;
  f.rigid_bodies = {b};
  f.camera_mid_exposure_ticks = 1000;
  f.transmit_ticks = 4000;
  f.params = params;
  return f;
}

NatNetSession::Event Feed(NatNetSession& s, const std::vector<uint8_t>& bytes) {
  return s.Accept(bytes.data(), bytes.size());
}

TEST(NatNetSession, LearnsVersionClockAndNamesThenDecodesFrames) {
  NatNetSession s;
  EXPECT_EQ(Feed(s, EncodeFrameOfData(Frame(1), kV41)), NatNetSession::Event::kDropped);
  EXPECT_EQ(s.dropped(DecodeError::kVersionUnknown), 1u);
  ServerInfo info;
  info.natnet_version = kV41;
  info.has_connection_info = true;
  info.clock_frequency_hz = 1000000;
  EXPECT_EQ(Feed(s, EncodeServerInfo(info)), NatNetSession::Event::kServerInfo);
  EXPECT_TRUE(s.needs_model_def());
  ModelDef names;
  names.rigid_bodies = {{"robot1", 3, -1, {}}};
  EXPECT_EQ(Feed(s, EncodeModelDef(names, kV41)), NatNetSession::Event::kModelDef);
  EXPECT_FALSE(s.needs_model_def());
  ASSERT_EQ(Feed(s, EncodeFrameOfData(Frame(2), kV41)), NatNetSession::Event::kFrame);
  const SourceFrame& f = s.frame();
  EXPECT_EQ(f.frame_number, 2u);
  EXPECT_EQ(f.capture_latency_ns, 3000000);  // 3000 ticks at 1 MHz
  ASSERT_EQ(f.bodies.size(), 1u);
  EXPECT_EQ(f.bodies[0].name, "robot1");
  EXPECT_EQ(f.bodies[0].x, 1.5);
  EXPECT_TRUE(f.bodies[0].tracking_valid);
  EXPECT_EQ(s.frames(), 1u);
}

// Issue 19: the stamps come from the network; a latency of 1.8e13 s overflowed the int64 ns
// conversion (undefined behaviour) and gave nonsense capture times.
TEST(NatNetSession, AnImpossibleCaptureLatencyIsUnknown) {
  NatNetSession s;
  ServerInfo info;
  info.natnet_version = kV41;
  info.has_connection_info = true;
  info.clock_frequency_hz = 1;
  Feed(s, EncodeServerInfo(info));
  ModelDef names;
  names.rigid_bodies = {{"robot1", 3, -1, {}}};
  Feed(s, EncodeModelDef(names, kV41));
  FrameOfData f = Frame(2);
  f.camera_mid_exposure_ticks = 0;
  f.transmit_ticks = 18000000000000000000ull;
  ASSERT_EQ(Feed(s, EncodeFrameOfData(f, kV41)), NatNetSession::Event::kFrame);
  EXPECT_EQ(s.frame().capture_latency_ns, -1);
  f.transmit_ticks = 2;  // 2 s at 1 Hz: plausible
  ASSERT_EQ(Feed(s, EncodeFrameOfData(f, kV41)), NatNetSession::Event::kFrame);
  EXPECT_EQ(s.frame().capture_latency_ns, 2000000000);
}

TEST(NatNetSession, AsksForNamesAgainWhenModelsChangeOrAnIdIsUnnamed) {
  NatNetSession s(kV41);
  ModelDef names;
  names.rigid_bodies = {{"robot1", 3, -1, {}}};
  Feed(s, EncodeModelDef(names, kV41));
  Feed(s, EncodeFrameOfData(Frame(1), kV41));
  EXPECT_FALSE(s.needs_model_def());
  Feed(s, EncodeFrameOfData(Frame(2, 0x02), kV41));  // tracked models changed
  EXPECT_TRUE(s.needs_model_def());
  Feed(s, EncodeModelDef(names, kV41));
  FrameOfData unnamed = Frame(3);
  unnamed.rigid_bodies[0].id = 8;
  Feed(s, EncodeFrameOfData(unnamed, kV41));
  EXPECT_TRUE(s.needs_model_def());
  EXPECT_EQ(s.frame().bodies[0].name, "");
  EXPECT_EQ(s.frame().capture_latency_ns, -1);  // no SERVERINFO: no clock
}

TEST(NatNetSession, FramesBeforeTheFirstModelDefSayTheirNamesAreNotKnown) {
  NatNetSession s(kV41);
  ASSERT_EQ(Feed(s, EncodeFrameOfData(Frame(1), kV41)), NatNetSession::Event::kFrame);
  EXPECT_FALSE(s.frame().names_known);
  EXPECT_FALSE(s.has_model_def());
  ModelDef names;
  names.rigid_bodies = {{"robot1", 3, -1, {}}};
  Feed(s, EncodeModelDef(names, kV41));
  ASSERT_EQ(Feed(s, EncodeFrameOfData(Frame(2), kV41)), NatNetSession::Event::kFrame);
  EXPECT_TRUE(s.frame().names_known);
}

TEST(NatNetSession, CountsDropsByReasonAndKeepsGoing) {
  NatNetSession s(kV41);
  const std::vector<uint8_t> good = EncodeFrameOfData(Frame(1), kV41);
  std::vector<uint8_t> cut(good.begin(), good.begin() + 20);
  EXPECT_EQ(Feed(s, cut), NatNetSession::Event::kDropped);
  EXPECT_EQ(s.dropped(DecodeError::kTruncated), 1u);
  EXPECT_EQ(s.last_error().message, "FRAMEOFDATA header: payload size 156 but 16 bytes follow");
  EXPECT_EQ(Feed(s, {99, 0, 0, 0}), NatNetSession::Event::kDropped);
  EXPECT_EQ(s.dropped(DecodeError::kUnknownMessage), 1u);
  EXPECT_EQ(Feed(s, EncodeFrameOfData(Frame(1), {3, 1, 0, 0})), NatNetSession::Event::kDropped);
  EXPECT_EQ(s.dropped_total(), 3u);
  EXPECT_EQ(Feed(s, good), NatNetSession::Event::kFrame);
  EXPECT_EQ(Feed(s, EncodeEmpty(NatNetMessage::kKeepAlive)), NatNetSession::Event::kIgnored);
}

}  // namespace
}  // namespace haul::mocap
