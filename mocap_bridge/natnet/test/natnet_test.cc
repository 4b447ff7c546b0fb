#include "haul/natnet/natnet.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <sstream>

#include "haul/natnet/natnet_encoder.h"

namespace haul::mocap {
namespace {

const NatNetVersion kV3{3, 1, 0, 0};
const NatNetVersion kV40{4, 0, 0, 0};
const NatNetVersion kV41{4, 1, 0, 0};

std::vector<uint8_t> Hex(const std::string& text) {
  std::vector<uint8_t> out;
  std::istringstream in(text);
  for (std::string byte; in >> byte;) out.push_back(static_cast<uint8_t>(std::stoul(byte, 0, 16)));
  return out;
}

// Little-endian bytes written field by field from the published layout, independently of the
// encoder under test.
class Bytes {
 public:
  template <class T>
  Bytes& Put(T v) {
    const size_t at = b_.size();
    b_.resize(at + sizeof(T));
    std::memcpy(b_.data() + at, &v, sizeof(T));
    return *this;
  }
  Bytes& I32(int32_t v) { return Put(v); }
  Bytes& F32(float v) { return Put(v); }
  Bytes& U16(uint16_t v) { return Put(v); }
  Bytes& Str(const std::string& s) {
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
    return *this;
  }
  Bytes& Raw(const std::vector<uint8_t>& r) {
    b_.insert(b_.end(), r.begin(), r.end());
    return *this;
  }
  // A rigid body as FRAMEOFDATA carries it.
  Bytes& Body(int32_t id, float x, float y, float z, uint16_t params) {
    I32(id).F32(x).F32(y).F32(z).F32(0).F32(0).F32(0).F32(1).F32(0.001f);
    return U16(params);
  }
  // The frame suffix: timecodes, timestamp, three camera ticks, [4.1 precision], params.
  Bytes& Suffix(bool v41) {
    I32(0).I32(0).Put(2.5).Put(uint64_t{10}).Put(uint64_t{20}).Put(uint64_t{30});
    if (v41) I32(5).I32(6);
    return U16(0);
  }
  // Packet with the header in front.
  std::vector<uint8_t> Packet(uint16_t id) const {
    Bytes p;
    p.U16(id).U16(static_cast<uint16_t>(b_.size())).Raw(b_);
    return p.b_;
  }
  size_t size() const { return b_.size(); }
  const std::vector<uint8_t>& bytes() const { return b_; }

 private:
  std::vector<uint8_t> b_;
};

// 4.1: count, byte count, contents.
Bytes& Sized(Bytes& b, int32_t count, const Bytes& contents) {
  return b.I32(count).I32(static_cast<int32_t>(contents.size())).Raw(contents.bytes());
}

// One frame, rigid body 2 at (1, 2, 0.5) turned 90 degrees about Motive's Y, tracked.
const char* kGoldenFrameV3 =
    "07 00 70 00"                                          // FRAMEOFDATA, 112 payload bytes
    " 07 00 00 00"                                         // frame number 7
    " 00 00 00 00  00 00 00 00"                            // no marker sets, no unlabeled markers
    " 01 00 00 00"                                         // 1 rigid body
    " 02 00 00 00  00 00 80 3f  00 00 00 40  00 00 00 3f"  // id 2, x 1, y 2, z 0.5
    " 00 00 00 00  f3 04 35 3f  00 00 00 00  f3 04 35 3f"  // qx 0, qy .7071, qz 0, qw .7071
    " 00 00 80 3e  01 00"                                  // mean error 0.25, params: tracked
    " 00 00 00 00  00 00 00 00  00 00 00 00  00 00 00 00"  // skeletons, labeled, plates, devices
    " 00 00 00 00  00 00 00 00"                            // timecode, subframe
    " 00 00 00 00 00 00 f8 3f"                             // timestamp 1.5 s
    " e8 03 00 00 00 00 00 00  4c 04 00 00 00 00 00 00  b0 04 00 00 00 00 00 00"  // ticks
    " 00 00";                                                                     // frame params

// The same frame in the 4.1 layout: a byte count after each count, assets, precision time.
const char* kGoldenFrameV41 =
    "07 00 9c 00"                // FRAMEOFDATA, 156 payload bytes
    " 07 00 00 00"               // frame number 7
    " 00 00 00 00  00 00 00 00"  // marker sets: count 0, 0 bytes
    " 00 00 00 00  00 00 00 00"  // unlabeled markers: count 0, 0 bytes
    " 01 00 00 00  26 00 00 00"  // rigid bodies: count 1, 38 bytes
    " 02 00 00 00  00 00 80 3f  00 00 00 40  00 00 00 3f"
    " 00 00 00 00  f3 04 35 3f  00 00 00 00  f3 04 35 3f"
    " 00 00 80 3e  01 00"
    " 00 00 00 00  00 00 00 00"  // skeletons
    " 00 00 00 00  00 00 00 00"  // assets
    " 00 00 00 00  00 00 00 00"  // labeled markers
    " 00 00 00 00  00 00 00 00"  // force plates
    " 00 00 00 00  00 00 00 00"  // devices
    " 00 00 00 00  00 00 00 00"  // timecode, subframe
    " 00 00 00 00 00 00 f8 3f"   // timestamp 1.5 s
    " e8 03 00 00 00 00 00 00  4c 04 00 00 00 00 00 00  b0 04 00 00 00 00 00 00"
    " 64 00 00 00  00 00 00 80"  // precision timestamp 100 s + 0x80000000
    " 00 00";

FrameOfData GoldenFrame(bool v41) {
  FrameOfData f;
  f.frame_number = 7;
  RigidBodyPose b;
  b.id = 2;
  b.x = 1.0f;
  b.y = 2.0f;
  b.z = 0.5f;
  b.qx = 0.0f;
  b.qy = 0.70710677f;
  b.qz = 0.0f;
  b.qw = 0.70710677f;
  b.mean_error_m = 0.25f;
  b.params = 1;
  f.rigid_bodies = {b};
  f.timestamp_s = 1.5;
  f.camera_mid_exposure_ticks = 1000;
  f.camera_data_received_ticks = 1100;
  f.transmit_ticks = 1200;
  if (v41) {
    f.precision_timestamp_s = 100;
    f.precision_timestamp_fraction = 0x80000000u;
  }
  return f;
}

void ExpectSameFrame(const FrameOfData& a, const FrameOfData& b) {
  EXPECT_EQ(a.frame_number, b.frame_number);
  ASSERT_EQ(a.rigid_bodies.size(), b.rigid_bodies.size());
  for (size_t i = 0; i < a.rigid_bodies.size(); ++i) {
    const RigidBodyPose& x = a.rigid_bodies[i];
    const RigidBodyPose& y = b.rigid_bodies[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.x, y.x);
    EXPECT_EQ(x.y, y.y);
    EXPECT_EQ(x.z, y.z);
    EXPECT_EQ(x.qx, y.qx);
    EXPECT_EQ(x.qy, y.qy);
    EXPECT_EQ(x.qz, y.qz);
    EXPECT_EQ(x.qw, y.qw);
    EXPECT_EQ(x.mean_error_m, y.mean_error_m);
    EXPECT_EQ(x.params, y.params);
  }
  EXPECT_EQ(a.timecode, b.timecode);
  EXPECT_EQ(a.timecode_subframe, b.timecode_subframe);
  EXPECT_EQ(a.timestamp_s, b.timestamp_s);
  EXPECT_EQ(a.camera_mid_exposure_ticks, b.camera_mid_exposure_ticks);
  EXPECT_EQ(a.camera_data_received_ticks, b.camera_data_received_ticks);
  EXPECT_EQ(a.transmit_ticks, b.transmit_ticks);
  EXPECT_EQ(a.precision_timestamp_s, b.precision_timestamp_s);
  EXPECT_EQ(a.precision_timestamp_fraction, b.precision_timestamp_fraction);
  EXPECT_EQ(a.params, b.params);
}

DecodeStatus Decode(const std::vector<uint8_t>& bytes, const NatNetVersion& v, NatNetPacket* p) {
  return DecodeNatNetPacket(bytes.data(), bytes.size(), v, p);
}

TEST(NatNetDecoder, DecodesGoldenV3FrameByteForByte) {
  NatNetPacket p;
  const DecodeStatus s = Decode(Hex(kGoldenFrameV3), kV3, &p);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(p.message, NatNetMessage::kFrameOfData);
  ExpectSameFrame(p.frame, GoldenFrame(false));
  EXPECT_TRUE(p.frame.rigid_bodies[0].tracking_valid());
}

TEST(NatNetDecoder, DecodesGoldenV41FrameByteForByte) {
  NatNetPacket p;
  const DecodeStatus s = Decode(Hex(kGoldenFrameV41), kV41, &p);
  ASSERT_TRUE(s.ok()) << s.message;
  ExpectSameFrame(p.frame, GoldenFrame(true));
}

TEST(NatNetEncoder, WritesTheGoldenFramesExactly) {
  EXPECT_EQ(EncodeFrameOfData(GoldenFrame(false), kV3), Hex(kGoldenFrameV3));
  EXPECT_EQ(EncodeFrameOfData(GoldenFrame(true), kV41), Hex(kGoldenFrameV41));
}

TEST(NatNetDecoder, AcceptsAnEndOfDataTag) {
  std::vector<uint8_t> bytes = Hex(kGoldenFrameV3);
  bytes[2] += 4;
  bytes.insert(bytes.end(), {0, 0, 0, 0});
  NatNetPacket p;
  EXPECT_TRUE(Decode(bytes, kV3, &p).ok());
}

// Every section populated, so that the decoder has to walk (3.x) or jump (4.1) over each.
Bytes FullFrame(bool v41) {
  Bytes markerset;
  markerset.Str("payload").I32(2).F32(1).F32(2).F32(3).F32(4).F32(5).F32(6);
  Bytes other;
  other.F32(7).F32(8).F32(9);
  Bytes bodies;
  bodies.Body(1, 0.1f, 0.2f, 0.3f, 1).Body(5, 1.5f, -2.5f, 0.0f, 0);
  Bytes skeletons;
  skeletons.I32(9).I32(1).Body(100, 0, 0, 0, 1);
  Bytes assets;  // one asset: id, 1 rigid body, 1 marker (id, pos, size, params, residual)
  assets.I32(3).I32(1).Body(300, 0, 0, 0, 1).I32(1);
  assets.I32(7).F32(0).F32(0).F32(0).F32(0.01f).U16(0).F32(0);
  Bytes labeled;
  labeled.I32(11).F32(1).F32(1).F32(1).F32(0.01f).U16(0).F32(0.0001f);
  Bytes plates;  // id, 2 channels of 1 and 2 samples
  plates.I32(1).I32(2).I32(1).F32(0.5f).I32(2).F32(1).F32(2);
  Bytes devices;  // id, 1 channel of 3 samples
  devices.I32(2).I32(1).I32(3).F32(1).F32(2).F32(3);

  Bytes f;
  f.I32(42);
  if (v41) {
    Sized(f, 1, markerset);
    Sized(f, 1, other);
    Sized(f, 2, bodies);
    Sized(f, 1, skeletons);
    Sized(f, 1, assets);
    Sized(f, 1, labeled);
    Sized(f, 1, plates);
    Sized(f, 1, devices);
  } else {
    f.I32(1).Raw(markerset.bytes()).I32(1).Raw(other.bytes()).I32(2).Raw(bodies.bytes());
    f.I32(1).Raw(skeletons.bytes()).I32(1).Raw(labeled.bytes()).I32(1).Raw(plates.bytes());
    f.I32(1).Raw(devices.bytes());
  }
  return f.Suffix(v41);
}

TEST(NatNetDecoder, SkipsEverySectionOfAFullV3Frame) {
  NatNetPacket p;
  const DecodeStatus s = Decode(FullFrame(false).Packet(7), kV3, &p);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(p.frame.frame_number, 42);
  ASSERT_EQ(p.frame.rigid_bodies.size(), 2u);
  EXPECT_EQ(p.frame.rigid_bodies[1].id, 5);
  EXPECT_FLOAT_EQ(p.frame.rigid_bodies[1].y, -2.5f);
  EXPECT_FALSE(p.frame.rigid_bodies[1].tracking_valid());
  EXPECT_EQ(p.frame.timestamp_s, 2.5);
  EXPECT_EQ(p.frame.transmit_ticks, 30u);
}

TEST(NatNetDecoder, SkipsEverySectionOfAFullV41Frame) {
  NatNetPacket p;
  const DecodeStatus s = Decode(FullFrame(true).Packet(7), kV41, &p);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(p.frame.rigid_bodies.size(), 2u);
  EXPECT_EQ(p.frame.rigid_bodies[0].id, 1);
  EXPECT_FLOAT_EQ(p.frame.rigid_bodies[0].z, 0.3f);
  EXPECT_EQ(p.frame.precision_timestamp_s, 5u);
  EXPECT_EQ(p.frame.precision_timestamp_fraction, 6u);
}

TEST(NatNetDecoder, DecodesServerInfo) {
  Bytes b;
  std::vector<uint8_t> name(256, 0);
  std::memcpy(name.data(), "Motive", 6);
  b.Raw(name).Raw({3, 1, 0, 0}).Raw({4, 1, 0, 0}).Put(uint64_t{10000000}).U16(1511);
  b.Put(uint8_t{1}).Raw({239, 255, 42, 99});
  NatNetPacket p;
  const DecodeStatus s = Decode(b.Packet(1), NatNetVersion{}, &p);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(p.message, NatNetMessage::kServerInfo);
  EXPECT_EQ(p.server_info.app_name, "Motive");
  EXPECT_EQ(p.server_info.natnet_version, kV41);
  EXPECT_TRUE(p.server_info.has_connection_info);
  EXPECT_EQ(p.server_info.clock_frequency_hz, 10000000u);
  EXPECT_EQ(p.server_info.data_port, 1511);
  EXPECT_TRUE(p.server_info.is_multicast);
  EXPECT_EQ(p.server_info.multicast_group, (std::array<uint8_t, 4>{239, 255, 42, 99}));
  EXPECT_EQ(EncodeServerInfo(p.server_info), b.Packet(1));
}

// MODELDEF with one description of every kind; only the rigid body is kept.
Bytes FullModelDef(const NatNetVersion& v) {
  const bool sized = v.HasByteCounts();
  std::vector<std::pair<int32_t, Bytes>> d(6);
  d[0].first = 0;
  d[0].second.Str("payload").I32(2).Str("m1").Str("m2");
  d[1].first = 1;
  d[1].second.Str("robot1").I32(4).I32(-1).F32(0).F32(0).F32(0).I32(1).F32(1).F32(2).F32(3).I32(0);
  if (v.major >= 4) d[1].second.Str("marker1");
  d[2].first = 2;
  d[2].second.Str("skel").I32(8).I32(1).Str("hip").I32(1).I32(-1).F32(0).F32(0).F32(0);
  d[3].first = 3;
  d[3].second.I32(1).Str("FP-1");
  for (int i = 0; i < 2 + 3 + 144 + 12; ++i) d[3].second.F32(0);
  d[3].second.I32(1).I32(0).I32(1).Str("Fz");
  d[4].first = 4;
  d[4].second.I32(2).Str("daq").Str("SN1").I32(0).I32(0).I32(2).Str("a").Str("b");
  d[5].first = 5;
  d[5].second.Str("cam1").F32(0).F32(0).F32(0).F32(0).F32(0).F32(0).F32(1);
  Bytes m;
  m.I32(static_cast<int32_t>(d.size()));
  for (const auto& [type, body] : d) {
    m.I32(type);
    if (sized) m.I32(static_cast<int32_t>(body.size()));
    m.Raw(body.bytes());
  }
  return m;
}

TEST(NatNetDecoder, KeepsRigidBodiesOfAFullModelDefInEveryLayout) {
  for (const NatNetVersion& v : {kV3, kV40, kV41}) {
    NatNetPacket p;
    const DecodeStatus s = Decode(FullModelDef(v).Packet(5), v, &p);
    ASSERT_TRUE(s.ok()) << v.ToString() << ": " << s.message;
    ASSERT_EQ(p.model_def.rigid_bodies.size(), 1u);
    EXPECT_EQ(p.model_def.rigid_bodies[0].name, "robot1");
    EXPECT_EQ(p.model_def.rigid_bodies[0].id, 4);
    EXPECT_EQ(p.model_def.skipped_descriptions, 5);
  }
}

TEST(NatNetDecoder, V41SkipsDescriptionTypesItDoesNotKnow) {
  Bytes m;
  m.I32(2).I32(6).I32(3).Raw({1, 2, 3});  // an asset description of 3 bytes
  m.I32(1).I32(26).Str("p").I32(1).I32(-1).F32(0).F32(0).F32(0).I32(0);
  NatNetPacket p;
  const DecodeStatus s = Decode(m.Packet(5), kV41, &p);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(p.model_def.rigid_bodies.size(), 1u);
  EXPECT_EQ(p.model_def.rigid_bodies[0].name, "p");
}

// --- malformed packets ----------------------------------------------------------------------

DecodeStatus DecodeBytes(const std::vector<uint8_t>& bytes, const NatNetVersion& v) {
  NatNetPacket p;
  return Decode(bytes, v, &p);
}

TEST(NatNetDecoder, RejectsAPacketShorterThanItsHeader) {
  const DecodeStatus s = DecodeBytes({7, 0, 0}, kV3);
  EXPECT_EQ(s.error, DecodeError::kTruncated);
  EXPECT_EQ(s.message, "header: packet of 3 bytes is shorter than the 4-byte header");
}

TEST(NatNetDecoder, RejectsADatagramShorterThanItsPayloadSize) {
  std::vector<uint8_t> bytes = Hex(kGoldenFrameV3);
  bytes.resize(100);
  const DecodeStatus s = DecodeBytes(bytes, kV3);
  EXPECT_EQ(s.error, DecodeError::kTruncated);
  EXPECT_EQ(s.message, "FRAMEOFDATA header: payload size 112 but 96 bytes follow");
}

TEST(NatNetDecoder, RejectsEveryTruncationOfAFrameInEveryLayout) {
  for (const NatNetVersion& v : {kV3, kV41}) {
    const std::vector<uint8_t> full = FullFrame(v.HasByteCounts()).Packet(7);
    for (size_t n = 4; n + 4 < full.size(); ++n) {  // the last 4 could be an end-of-data tag
      std::vector<uint8_t> cut(full.begin(), full.begin() + n);
      const uint16_t payload = static_cast<uint16_t>(n - 4);
      std::memcpy(cut.data() + 2, &payload, 2);
      const DecodeStatus s = DecodeBytes(cut, v);
      EXPECT_FALSE(s.ok()) << v.ToString() << " cut at " << n;
      EXPECT_FALSE(s.message.empty());
    }
  }
}

TEST(NatNetDecoder, NamesACountThatRunsPastTheEnd) {
  std::vector<uint8_t> bytes = Hex(kGoldenFrameV3);
  const int32_t huge = 1000;
  std::memcpy(bytes.data() + 16, &huge, 4);  // the rigid-body count
  const DecodeStatus s = DecodeBytes(bytes, kV3);
  EXPECT_EQ(s.error, DecodeError::kCountOverrun);
  EXPECT_EQ(s.message,
            "FRAMEOFDATA rigid_bodies: count 1000 needs at least 38000 bytes at offset 16, 96 "
            "left");
}

TEST(NatNetDecoder, NamesANegativeCount) {
  std::vector<uint8_t> bytes = Hex(kGoldenFrameV3);
  const int32_t negative = -3;
  std::memcpy(bytes.data() + 8, &negative, 4);  // the marker-set count
  const DecodeStatus s = DecodeBytes(bytes, kV3);
  EXPECT_EQ(s.error, DecodeError::kBadValue);
  EXPECT_EQ(s.message, "FRAMEOFDATA marker_sets: negative count -3");
}

TEST(NatNetDecoder, NamesAV41ByteCountThatRunsPastTheEnd) {
  std::vector<uint8_t> bytes = Hex(kGoldenFrameV41);
  const int32_t bytes_count = 5000;
  std::memcpy(bytes.data() + 28, &bytes_count, 4);  // rigid bodies' byte count
  const DecodeStatus s = DecodeBytes(bytes, kV41);
  EXPECT_EQ(s.error, DecodeError::kCountOverrun);
  EXPECT_EQ(s.message, "FRAMEOFDATA rigid_bodies: byte count 5000 at offset 24, 128 left");
}

TEST(NatNetDecoder, NamesAV41ByteCountThatDisagreesWithTheSection) {
  std::vector<uint8_t> bytes = Hex(kGoldenFrameV41);
  bytes[28] = 40;  // rigid bodies say 40 bytes, hold 38
  const DecodeStatus s = DecodeBytes(bytes, kV41);
  EXPECT_EQ(s.error, DecodeError::kByteCountMismatch);
  EXPECT_EQ(s.message,
            "FRAMEOFDATA rigid_bodies: byte count says the section ends at offset 68, its "
            "contents end at 66");
}

TEST(NatNetDecoder, NamesAnUnknownMessageId) {
  const DecodeStatus s = DecodeBytes({42, 0, 0, 0}, kV3);
  EXPECT_EQ(s.error, DecodeError::kUnknownMessage);
  EXPECT_EQ(s.message, "header: message id 42 is not a NatNet message");
}

TEST(NatNetDecoder, RejectsAFrameDecodedWithTheWrongLayout) {
  const DecodeStatus as_v41 = DecodeBytes(Hex(kGoldenFrameV3), kV41);
  EXPECT_FALSE(as_v41.ok());
  const DecodeStatus as_v3 = DecodeBytes(Hex(kGoldenFrameV41), kV3);
  EXPECT_EQ(as_v3.error, DecodeError::kCountOverrun);
  EXPECT_EQ(as_v3.message,
            "FRAMEOFDATA force_plates: count 16181 needs at least 129448 bytes at offset 54, 102 "
            "left");
}

TEST(NatNetDecoder, NamesBytesAfterTheLastField) {
  std::vector<uint8_t> bytes = Hex(kGoldenFrameV3);
  bytes[2] += 8;
  bytes.insert(bytes.end(), 8, 0);
  const DecodeStatus s = DecodeBytes(bytes, kV3);
  EXPECT_EQ(s.error, DecodeError::kTrailingBytes);
  EXPECT_EQ(s.message,
            "FRAMEOFDATA end: 8 bytes after the last field at offset 112 (expected none, or a "
            "4-byte end-of-data tag): is the version 3.1.0.0 right?");
}

TEST(NatNetDecoder, RejectsUnsupportedAndUnknownVersions) {
  ServerInfo old;
  old.natnet_version = {2, 9, 0, 0};
  const DecodeStatus s = DecodeBytes(EncodeServerInfo(old), {});
  EXPECT_EQ(s.error, DecodeError::kUnsupportedVersion);
  EXPECT_EQ(s.message, "SERVERINFO natnet_version: 2.9.0.0 is not supported (3.0 to 4.x)");
  const DecodeStatus unknown = DecodeBytes(Hex(kGoldenFrameV3), {});
  EXPECT_EQ(unknown.error, DecodeError::kVersionUnknown);
  EXPECT_EQ(unknown.message,
            "FRAMEOFDATA version: the server's NatNet version is not known yet (no SERVERINFO)");
  EXPECT_EQ(DecodeBytes(Hex(kGoldenFrameV3), {5, 0, 0, 0}).error, DecodeError::kUnsupportedVersion);
}

TEST(NatNetDecoder, NamesAnUnterminatedString) {
  Bytes f;
  f.I32(1).I32(1).Raw({'a', 'b', 'c', 'd', 'e'});
  const DecodeStatus s = DecodeBytes(f.Packet(7), kV3);
  EXPECT_EQ(s.error, DecodeError::kBadValue);
  EXPECT_EQ(s.message, "FRAMEOFDATA marker_sets.name: string at offset 8 has no terminating NUL");
}

TEST(NatNetDecoder, NamesAnUnknownV3DescriptionType) {
  Bytes m;
  m.I32(1).I32(9);
  const DecodeStatus s = DecodeBytes(m.Packet(5), kV3);
  EXPECT_EQ(s.error, DecodeError::kBadValue);
  EXPECT_EQ(s.message, "MODELDEF descriptions.type: unknown description type 9");
}

TEST(NatNetDecoder, SurvivesRandomCorruption) {
  std::mt19937 rng(6);
  for (const NatNetVersion& v : {kV3, kV41}) {
    const std::vector<std::vector<uint8_t>> seeds = {FullFrame(v.HasByteCounts()).Packet(7),
                                                     FullModelDef(v).Packet(5)};
    for (const std::vector<uint8_t>& seed : seeds) {
      for (int trial = 0; trial < 3000; ++trial) {
        std::vector<uint8_t> bytes = seed;
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int i = 0; i < flips; ++i) bytes[4 + rng() % (bytes.size() - 4)] = rng() & 0xFF;
        NatNetPacket p;
        const DecodeStatus s = Decode(bytes, v, &p);
        EXPECT_EQ(s.ok(), s.message.empty());
      }
    }
  }
}

// --- property tests: decode(encode(x)) == x ------------------------------------------------

FrameOfData RandomFrame(std::mt19937& rng, bool v41) {
  std::uniform_real_distribution<float> pos(-10.0f, 10.0f);
  FrameOfData f;
  f.frame_number = static_cast<int32_t>(rng() & 0x7FFFFFFF);
  f.rigid_bodies.resize(rng() % 12);
  for (RigidBodyPose& b : f.rigid_bodies) {
    b.id = static_cast<int32_t>(rng() % 1000);
    b.x = pos(rng);
    b.y = pos(rng);
    b.z = pos(rng);
    b.qx = pos(rng);
    b.qy = pos(rng);
    b.qz = pos(rng);
    b.qw = pos(rng);
    b.mean_error_m = pos(rng);
    b.params = static_cast<uint16_t>(rng());
  }
  f.timecode = rng();
  f.timecode_subframe = rng();
  f.timestamp_s = std::uniform_real_distribution<double>(0, 1e6)(rng);
  f.camera_mid_exposure_ticks = (uint64_t{rng()} << 32) | rng();
  f.camera_data_received_ticks = rng();
  f.transmit_ticks = rng();
  if (v41) {
    f.precision_timestamp_s = rng();
    f.precision_timestamp_fraction = rng();
  }
  f.params = static_cast<uint16_t>(rng());
  return f;
}

TEST(NatNetCodec, FrameRoundTripsInEveryLayout) {
  std::mt19937 rng(61);
  for (const NatNetVersion& v : {kV3, kV40, kV41}) {
    for (int trial = 0; trial < 200; ++trial) {
      const FrameOfData f = RandomFrame(rng, v.HasByteCounts());
      NatNetPacket p;
      const DecodeStatus s = Decode(EncodeFrameOfData(f, v), v, &p);
      ASSERT_TRUE(s.ok()) << s.message;
      ExpectSameFrame(p.frame, f);
    }
  }
}

TEST(NatNetCodec, ModelDefRoundTripsInEveryLayout) {
  std::mt19937 rng(62);
  for (const NatNetVersion& v : {kV3, kV40, kV41}) {
    for (int trial = 0; trial < 50; ++trial) {
      ModelDef m;
      m.rigid_bodies.resize(rng() % 8);
      for (RigidBodyDescription& d : m.rigid_bodies) {
        d.name = "body" + std::to_string(rng() % 100);
        d.id = static_cast<int32_t>(rng() % 100);
        d.parent_id = -1;
        d.offset_m = {0.5f, -0.25f, static_cast<float>(rng() % 7)};
      }
      NatNetPacket p;
      const DecodeStatus s = Decode(EncodeModelDef(m, v), v, &p);
      ASSERT_TRUE(s.ok()) << s.message;
      ASSERT_EQ(p.model_def.rigid_bodies.size(), m.rigid_bodies.size());
      for (size_t i = 0; i < m.rigid_bodies.size(); ++i) {
        EXPECT_EQ(p.model_def.rigid_bodies[i].name, m.rigid_bodies[i].name);
        EXPECT_EQ(p.model_def.rigid_bodies[i].id, m.rigid_bodies[i].id);
        EXPECT_EQ(p.model_def.rigid_bodies[i].parent_id, m.rigid_bodies[i].parent_id);
        EXPECT_EQ(p.model_def.rigid_bodies[i].offset_m, m.rigid_bodies[i].offset_m);
      }
    }
  }
}

TEST(NatNetCodec, RequestsDecodeAsTheirMessage) {
  for (NatNetMessage m :
       {NatNetMessage::kKeepAlive, NatNetMessage::kRequestModelDef, NatNetMessage::kDisconnect}) {
    NatNetPacket p;
    ASSERT_TRUE(Decode(EncodeEmpty(m), {}, &p).ok());
    EXPECT_EQ(p.message, m);
  }
  const std::vector<uint8_t> connect = EncodeConnect("haul-mocap-bridge", kV41);
  EXPECT_EQ(connect.size(), 4u + 264u);
  NatNetPacket p;
  ASSERT_TRUE(Decode(connect, {}, &p).ok());
  EXPECT_EQ(p.message, NatNetMessage::kConnect);
}

TEST(NatNetEncoder, RefusesAPayloadTooBigForTheHeader) {
  FrameOfData f;
  f.rigid_bodies.resize(2000);
  try {
    EncodeFrameOfData(f, kV3);
    FAIL();
  } catch (const std::length_error& e) {
    EXPECT_STREQ(e.what(),
                 "natnet encoder: payload of 76074 bytes does not fit the 16-bit size in the "
                 "header");
  }
}

TEST(NatNetDecodeError, EveryErrorHasAName) {
  for (size_t i = 0; i < kDecodeErrorCount; ++i) {
    EXPECT_STRNE(ToString(static_cast<DecodeError>(i)), "invalid") << i;
  }
}

}  // namespace
}  // namespace haul::mocap
