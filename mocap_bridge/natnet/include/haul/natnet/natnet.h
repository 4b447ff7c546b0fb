#pragma once
// OptiTrack NatNet packets, decoded directly from their bytes (no vendor SDK).
//
// A NatNet packet is a 4-byte header (uint16 message id, uint16 payload size, little endian)
// and a payload. This header covers the messages the bridge needs: SERVERINFO (the server's
// NatNet version and clock), MODELDEF (rigid-body names) and FRAMEOFDATA (rigid-body poses),
// in the NatNet 3.x layout and in the 4.1+ layout, which adds a byte count after each count
// and an assets section. NatNet 4.0 is decoded as 3.x plus marker names in MODELDEF.
//
// The decoder is a pure function over a byte span: no I/O, no globals, no exceptions. It never
// reads past `size`; a packet that is truncated, whose counts run past its end, whose 4.1 byte
// counts disagree with its contents, or that has an unknown message id or an unsupported
// version is rejected with a DecodeError and a message naming the field and the value.
//
// Positions are as the server sent them (metres, Motive's frame: Y up unless Motive streams Z
// up); quaternions are (qx, qy, qz, qw) in the same frame.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace haul::mocap {

enum class NatNetMessage : uint16_t {
  kConnect = 0,
  kServerInfo = 1,
  kRequest = 2,
  kResponse = 3,
  kRequestModelDef = 4,
  kModelDef = 5,
  kRequestFrameOfData = 6,
  kFrameOfData = 7,
  kMessageString = 8,
  kDisconnect = 9,
  kKeepAlive = 10,
  kUnrecognizedRequest = 100,
};

inline constexpr size_t kNatNetHeaderBytes = 4;
inline constexpr size_t kNatNetNameBytes = 256;  // fixed-size app name in SERVERINFO / CONNECT

struct NatNetVersion {
  uint8_t major = 0;
  uint8_t minor = 0;
  uint8_t build = 0;
  uint8_t revision = 0;

  bool known() const { return major != 0; }
  // The 4.1+ layout: a byte count after every count in FRAMEOFDATA and every MODELDEF type.
  bool HasByteCounts() const { return major > 4 || (major == 4 && minor >= 1); }
  std::string ToString() const;  // "4.1.0.0"
  bool operator==(const NatNetVersion& o) const;
};

// Versions this decoder reads: 3.0 up to 4.x.
bool IsSupported(const NatNetVersion& version);
// "auto" -> unknown version; "4.1" -> 4.1.0.0. Throws std::invalid_argument naming the text
// when it is neither "auto" nor a supported version.
NatNetVersion ParseNatNetVersion(const std::string& text);

struct ServerInfo {
  std::string app_name;                  // e.g. "Motive"
  std::array<uint8_t, 4> app_version{};  // major.minor.build.revision
  NatNetVersion natnet_version;
  // The rest is sent by NatNet 3+ servers (a 264-byte payload without it is accepted).
  bool has_connection_info = false;
  uint64_t clock_frequency_hz = 0;  // ticks per second of the camera timestamps
  uint16_t data_port = 0;
  bool is_multicast = false;
  std::array<uint8_t, 4> multicast_group{};
};

struct RigidBodyDescription {
  std::string name;
  int32_t id = 0;
  int32_t parent_id = -1;
  std::array<float, 3> offset_m{};
};

// The data descriptions of a MODELDEF packet. Only rigid bodies are kept; other descriptions
// (marker sets, skeletons, force plates, devices, cameras, assets) are checked and skipped.
struct ModelDef {
  std::vector<RigidBodyDescription> rigid_bodies;
  int32_t skipped_descriptions = 0;
};

struct RigidBodyPose {
  int32_t id = 0;
  float x = 0.0f, y = 0.0f, z = 0.0f;
  float qx = 0.0f, qy = 0.0f, qz = 0.0f, qw = 1.0f;
  float mean_error_m = 0.0f;  // mean marker residual
  uint16_t params = 0;        // bit 0: tracked in this frame
  bool tracking_valid() const { return (params & 0x01) != 0; }
};

struct FrameOfData {
  int32_t frame_number = 0;
  std::vector<RigidBodyPose> rigid_bodies;  // top-level rigid bodies only (not skeleton bones)
  uint32_t timecode = 0;
  uint32_t timecode_subframe = 0;
  double timestamp_s = 0.0;  // server time since Motive started
  uint64_t camera_mid_exposure_ticks = 0;
  uint64_t camera_data_received_ticks = 0;
  uint64_t transmit_ticks = 0;
  uint32_t precision_timestamp_s = 0;  // 4.1+ only (PTP); 0 when absent
  uint32_t precision_timestamp_fraction = 0;
  uint16_t params = 0;  // bit 0: recording, bit 1: tracked models changed
  bool tracked_models_changed() const { return (params & 0x02) != 0; }
};

enum class DecodeError : uint8_t {
  kNone = 0,
  kTruncated,           // shorter than its header says, or than a field it must hold
  kCountOverrun,        // a count (or 4.1 byte count) runs past the end of the packet
  kByteCountMismatch,   // 4.1: a section's byte count disagrees with what it holds
  kBadValue,            // negative count, unterminated string, unknown description type
  kUnknownMessage,      // a message id the bridge does not handle
  kUnsupportedVersion,  // SERVERINFO with a NatNet version outside 3.0..4.x
  kVersionUnknown,      // FRAMEOFDATA / MODELDEF before the version is known
  kTrailingBytes,       // FRAMEOFDATA longer than its layout: most likely the wrong version
};
inline constexpr size_t kDecodeErrorCount = 9;
const char* ToString(DecodeError error);  // "truncated", "count_overrun", ...

struct DecodeStatus {
  DecodeError error = DecodeError::kNone;
  // What is wrong, naming the field and its value:
  //   "FRAMEOFDATA rigid_bodies: count 1000 needs 38000 bytes at offset 16, 24 left"
  std::string message;
  bool ok() const { return error == DecodeError::kNone; }
};

// One decoded packet. `message` says which member was filled; the others keep their contents
// (so that one NatNetPacket can be reused without allocating on every frame).
struct NatNetPacket {
  NatNetMessage message = NatNetMessage::kFrameOfData;
  ServerInfo server_info;
  ModelDef model_def;
  FrameOfData frame;
};

// Decodes one UDP payload. `version` is the server's NatNet version (from SERVERINFO, or
// configured for replays); it is not needed for SERVERINFO and the small requests. CONNECT,
// KEEPALIVE, REQUEST_MODELDEF and DISCONNECT decode with nothing filled. Bytes after the
// payload size given in the header are ignored, and so is a 4-byte end-of-data tag after a
// frame's last field.
DecodeStatus DecodeNatNetPacket(const uint8_t* data, size_t size, const NatNetVersion& version,
                                NatNetPacket* out);

}  // namespace haul::mocap
