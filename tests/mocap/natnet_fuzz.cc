// libFuzzer target over the NatNet decoder (built with clang++ -fsanitize=fuzzer,address,
// undefined by tests/mocap/CMakeLists.txt). The first byte picks the NatNet version the rest
// of the input is decoded with. Beyond "no crash, no read past the end, no UB", it checks that
// a decode that succeeds says so consistently, and that a decoded frame re-encodes and decodes
// to the same rigid bodies.

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "haul/common/assert.h"
#include "haul/natnet/natnet.h"
#include "haul/natnet/natnet_encoder.h"

namespace {

haul::mocap::NatNetVersion VersionFromByte(uint8_t b) {
  switch (b) {
    case 0:
      return {};
    case 1:
      return {3, 0, 0, 0};
    case 2:
      return {3, 1, 0, 0};
    case 3:
      return {4, 0, 0, 0};
    case 4:
      return {4, 1, 0, 0};
    case 5:
      return {4, 2, 0, 0};
    default:
      return {static_cast<uint8_t>(b >> 4), static_cast<uint8_t>(b & 15), 0, 0};
  }
}

void CheckFrameRoundTrip(const haul::mocap::FrameOfData& f, const haul::mocap::NatNetVersion& v) {
  std::vector<uint8_t> again;
  try {
    haul::mocap::EncodeFrameOfData(f, v, &again);
  } catch (const std::length_error&) {
    return;
  }
  haul::mocap::NatNetPacket p;
  HAUL_ASSERT(haul::mocap::DecodeNatNetPacket(again.data(), again.size(), v, &p).ok(),
              "a decoded frame, encoded again, decodes");
  HAUL_ASSERT(p.frame.rigid_bodies.size() == f.rigid_bodies.size(),
              "the round trip keeps every rigid body");
  for (size_t i = 0; i < f.rigid_bodies.size(); ++i) {
    HAUL_ASSERT(
        std::memcmp(&p.frame.rigid_bodies[i], &f.rigid_bodies[i], sizeof(f.rigid_bodies[i])) == 0,
        "the round trip keeps each rigid body's bytes");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const haul::mocap::NatNetVersion v = VersionFromByte(data[0]);
  // A copy of exactly the packet's bytes, so that ASan sees any read past its end.
  std::vector<uint8_t> packet(data + 1, data + size);
  haul::mocap::NatNetPacket p;
  const haul::mocap::DecodeStatus s = haul::mocap::DecodeNatNetPacket(
      packet.empty() ? nullptr : packet.data(), packet.size(), v, &p);
  HAUL_ASSERT(s.ok() == s.message.empty(), "a decode has a message exactly when it fails");
  if (s.ok() && p.message == haul::mocap::NatNetMessage::kFrameOfData)
    CheckFrameRoundTrip(p.frame, v);
  return 0;
}
