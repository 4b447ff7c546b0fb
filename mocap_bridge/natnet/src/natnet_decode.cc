// NatNet decoder. Every read goes through Reader, which checks the bytes left first; a count is
// checked against the smallest size its items can have before any loop runs, so a hostile count
// costs nothing. This file depends on the standard library only: the fuzzer compiles it alone.

#include <cstring>
#include <regex>
#include <stdexcept>
#include <string>

#include "haul/natnet/natnet.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "NatNet is little endian; so is the host");

namespace haul::mocap {
namespace {

constexpr size_t kRigidBodyBytes = 4 + 7 * 4 + 4 + 2;  // id, pose, mean error, params
constexpr size_t kLabeledMarkerBytes = 4 + 3 * 4 + 4 + 2 + 4;
constexpr size_t kSenderBytes = kNatNetNameBytes + 4 + 4;
constexpr size_t kServerInfoBytes = kSenderBytes + 8 + 2 + 1 + 4;

class Reader {
 public:
  Reader(const uint8_t* data, size_t size, const char* what)
      : data_(data), size_(size), what_(what) {}

  bool ok() const { return status_.ok(); }
  size_t offset() const { return offset_; }
  size_t remaining() const { return size_ - offset_; }
  DecodeStatus TakeStatus() { return std::move(status_); }

  bool Fail(DecodeError error, const std::string& field, const std::string& what) {
    if (ok()) status_ = {error, std::string(what_) + " " + field + ": " + what};
    return false;
  }

  bool Need(const char* field, size_t bytes) {
    if (bytes <= remaining()) return true;
    return Fail(DecodeError::kTruncated, field,
                "needs " + std::to_string(bytes) + " bytes at offset " + std::to_string(offset_) +
                    ", " + std::to_string(remaining()) + " left");
  }

  template <class T>
  bool Read(const char* field, T* value) {
    if (!Need(field, sizeof(T))) return false;
    std::memcpy(value, data_ + offset_, sizeof(T));
    offset_ += sizeof(T);
    return true;
  }

  bool Skip(const char* field, size_t bytes) {
    if (!Need(field, bytes)) return false;
    offset_ += bytes;
    return true;
  }

  // A NUL-terminated string; `out` may be null to skip it.
  bool ReadString(const char* field, std::string* out) {
    const void* nul = std::memchr(data_ + offset_, '\0', remaining());
    if (nul == nullptr) {
      return Fail(DecodeError::kBadValue, field,
                  "string at offset " + std::to_string(offset_) + " has no terminating NUL");
    }
    const size_t length = static_cast<const uint8_t*>(nul) - (data_ + offset_);
    if (out != nullptr) out->assign(reinterpret_cast<const char*>(data_ + offset_), length);
    offset_ += length + 1;
    return true;
  }

  // An int32 count whose items take at least `item_bytes` each: rejects negative counts and
  // counts that cannot fit in what is left.
  bool ReadCount(const char* field, size_t item_bytes, int32_t* count) {
    if (!Read(field, count)) return false;
    if (*count < 0) {
      return Fail(DecodeError::kBadValue, field, "negative count " + std::to_string(*count));
    }
    return FitsCount(field, item_bytes, static_cast<size_t>(*count), remaining());
  }

  bool FitsCount(const char* field, size_t item_bytes, size_t count, size_t room) {
    if (item_bytes == 0 || count <= room / item_bytes) return true;
    return Fail(DecodeError::kCountOverrun, field,
                "count " + std::to_string(count) + " needs at least " +
                    std::to_string(count * item_bytes) + " bytes at offset " +
                    std::to_string(offset_) + ", " + std::to_string(room) + " left");
  }

 private:
  const uint8_t* data_;
  size_t size_;
  const char* what_;
  size_t offset_ = 0;
  DecodeStatus status_;
};

// A 4.1+ section: the count is followed by the section's size in bytes.
struct Section {
  int32_t count = 0;
  size_t end = 0;  // offset just past the section (4.1+); 0 otherwise
};

bool ReadSection(Reader& r, const NatNetVersion& v, const char* field, size_t item_bytes,
                 Section* s) {
  if (!r.ReadCount(field, item_bytes, &s->count)) return false;
  if (!v.HasByteCounts()) return true;
  int32_t bytes = 0;
  if (!r.Read(field, &bytes)) return false;
  if (bytes < 0 || static_cast<size_t>(bytes) > r.remaining()) {
    return r.Fail(DecodeError::kCountOverrun, field,
                  "byte count " + std::to_string(bytes) + " at offset " +
                      std::to_string(r.offset() - 4) + ", " + std::to_string(r.remaining()) +
                      " left");
  }
  s->end = r.offset() + static_cast<size_t>(bytes);
  return r.FitsCount(field, item_bytes, static_cast<size_t>(s->count), static_cast<size_t>(bytes));
}

// 4.1+: the section must end exactly where its byte count says.
bool EndSection(Reader& r, const NatNetVersion& v, const char* field, const Section& s) {
  if (!v.HasByteCounts() || r.offset() == s.end) return true;
  return r.Fail(DecodeError::kByteCountMismatch, field,
                "byte count says the section ends at offset " + std::to_string(s.end) +
                    ", its contents end at " + std::to_string(r.offset()));
}

// Skips a section. 4.1+ jumps by its byte count; 3.x walks it with `walk`.
template <class Walk>
bool SkipSection(Reader& r, const NatNetVersion& v, const char* field, size_t item_bytes,
                 Walk walk) {
  Section s;
  if (!ReadSection(r, v, field, item_bytes, &s)) return false;
  if (v.HasByteCounts()) return r.Skip(field, s.end - r.offset());
  for (int32_t i = 0; i < s.count; ++i) {
    if (!walk()) return false;
  }
  return true;
}

bool ReadRigidBody(Reader& r, RigidBodyPose* b) {
  return r.Read("rigid_bodies.id", &b->id) && r.Read("rigid_bodies.x", &b->x) &&
         r.Read("rigid_bodies.y", &b->y) && r.Read("rigid_bodies.z", &b->z) &&
         r.Read("rigid_bodies.qx", &b->qx) && r.Read("rigid_bodies.qy", &b->qy) &&
         r.Read("rigid_bodies.qz", &b->qz) && r.Read("rigid_bodies.qw", &b->qw) &&
         r.Read("rigid_bodies.mean_error", &b->mean_error_m) &&
         r.Read("rigid_bodies.params", &b->params);
}

// Items of `bytes` bytes each behind an int32 count (e.g. channel frames of floats).
bool SkipCounted(Reader& r, const char* field, size_t bytes) {
  int32_t n = 0;
  return r.ReadCount(field, bytes, &n) && r.Skip(field, static_cast<size_t>(n) * bytes);
}

// Force plates and devices share one layout: id, channels, each a counted list of floats.
bool SkipAnalog(Reader& r, const char* field) {
  int32_t channels = 0;
  if (!r.Skip(field, 4) || !r.ReadCount(field, 4, &channels)) return false;
  for (int32_t c = 0; c < channels; ++c) {
    if (!SkipCounted(r, field, 4)) return false;
  }
  return true;
}

bool ReadRigidBodies(Reader& r, const NatNetVersion& v, std::vector<RigidBodyPose>* bodies) {
  Section s;
  if (!ReadSection(r, v, "rigid_bodies", kRigidBodyBytes, &s)) return false;
  bodies->resize(static_cast<size_t>(s.count));
  for (RigidBodyPose& b : *bodies) {
    if (!ReadRigidBody(r, &b)) return false;
  }
  return EndSection(r, v, "rigid_bodies", s);
}

bool SkipMarkerSetsAndMarkers(Reader& r, const NatNetVersion& v) {
  return SkipSection(r, v, "marker_sets", 5,
                     [&] {
                       return r.ReadString("marker_sets.name", nullptr) &&
                              SkipCounted(r, "marker_sets.markers", 12);
                     }) &&
         SkipSection(r, v, "other_markers", 12, [&] { return r.Skip("other_markers", 12); });
}

bool SkipSkeletonsToDevices(Reader& r, const NatNetVersion& v) {
  if (!SkipSection(r, v, "skeletons", 8, [&] {
        return r.Skip("skeletons.id", 4) && SkipCounted(r, "skeletons.bones", kRigidBodyBytes);
      })) {
    return false;
  }
  if (v.HasByteCounts() && !SkipSection(r, v, "assets", 8, [] { return true; })) return false;
  return SkipSection(r, v, "labeled_markers", kLabeledMarkerBytes,
                     [&] { return r.Skip("labeled_markers", kLabeledMarkerBytes); }) &&
         SkipSection(r, v, "force_plates", 8, [&] { return SkipAnalog(r, "force_plates"); }) &&
         SkipSection(r, v, "devices", 8, [&] { return SkipAnalog(r, "devices"); });
}

bool ReadFrameSuffix(Reader& r, const NatNetVersion& v, FrameOfData* f) {
  if (!r.Read("timecode", &f->timecode) || !r.Read("timecode_subframe", &f->timecode_subframe) ||
      !r.Read("timestamp", &f->timestamp_s) ||
      !r.Read("camera_mid_exposure_timestamp", &f->camera_mid_exposure_ticks) ||
      !r.Read("camera_data_received_timestamp", &f->camera_data_received_ticks) ||
      !r.Read("transmit_timestamp", &f->transmit_ticks)) {
    return false;
  }
  f->precision_timestamp_s = 0;
  f->precision_timestamp_fraction = 0;
  if (v.HasByteCounts() &&
      (!r.Read("precision_timestamp_secs", &f->precision_timestamp_s) ||
       !r.Read("precision_timestamp_fractional_secs", &f->precision_timestamp_fraction))) {
    return false;
  }
  if (!r.Read("params", &f->params)) return false;
  // Some servers end the frame with a 4-byte end-of-data tag; anything longer means the packet
  // was not written in the layout of `v`.
  if (r.remaining() == 0 || r.remaining() == 4) return true;
  return r.Fail(DecodeError::kTrailingBytes, "end",
                std::to_string(r.remaining()) + " bytes after the last field at offset " +
                    std::to_string(r.offset()) +
                    " (expected none, or a 4-byte end-of-data tag): is the version " +
                    v.ToString() + " right?");
}

bool DecodeFrame(Reader& r, const NatNetVersion& v, FrameOfData* f) {
  return r.Read("frame_number", &f->frame_number) && SkipMarkerSetsAndMarkers(r, v) &&
         ReadRigidBodies(r, v, &f->rigid_bodies) && SkipSkeletonsToDevices(r, v) &&
         ReadFrameSuffix(r, v, f);
}

// --- MODELDEF ---------------------------------------------------------------------------

bool SkipStrings(Reader& r, const char* field) {
  int32_t n = 0;
  if (!r.ReadCount(field, 1, &n)) return false;
  for (int32_t i = 0; i < n; ++i) {
    if (!r.ReadString(field, nullptr)) return false;
  }
  return true;
}

bool ReadRigidBodyDescription(Reader& r, const NatNetVersion& v, RigidBodyDescription* d) {
  if (!r.ReadString("rigid_body.name", &d->name) || !r.Read("rigid_body.id", &d->id) ||
      !r.Read("rigid_body.parent_id", &d->parent_id) ||
      !r.Read("rigid_body.offset", &d->offset_m)) {
    return false;
  }
  int32_t markers = 0;
  if (!r.ReadCount("rigid_body.markers", 16, &markers)) return false;
  if (!r.Skip("rigid_body.markers", static_cast<size_t>(markers) * 16)) return false;
  if (v.major < 4) return true;
  for (int32_t i = 0; i < markers; ++i) {
    if (!r.ReadString("rigid_body.marker_name", nullptr)) return false;
  }
  return true;
}

// Descriptions that carry no rigid body (3.x has no byte count to jump over them).
bool SkipDescription(Reader& r, int32_t type) {
  switch (type) {
    case 0:  // marker set: name and marker names
      return r.ReadString("markerset.name", nullptr) && SkipStrings(r, "markerset.markers");
    case 2: {  // skeleton: name, id and bones (name, id, parent, offset)
      int32_t bones = 0;
      if (!r.ReadString("skeleton.name", nullptr) || !r.Skip("skeleton.id", 4) ||
          !r.ReadCount("skeleton.bones", 21, &bones)) {
        return false;
      }
      for (int32_t i = 0; i < bones; ++i) {
        if (!r.ReadString("skeleton.bone.name", nullptr) || !r.Skip("skeleton.bone", 20)) {
          return false;
        }
      }
      return true;
    }
    case 3:  // force plate: id, serial, size, origin, calibration, corners, types, channels
      return r.Skip("force_plate.id", 4) && r.ReadString("force_plate.serial", nullptr) &&
             r.Skip("force_plate.geometry", (2 + 3 + 144 + 12) * 4 + 8) &&
             SkipStrings(r, "force_plate.channels");
    case 4:  // device: id, name, serial, types, channels
      return r.Skip("device.id", 4) && r.ReadString("device.name", nullptr) &&
             r.ReadString("device.serial", nullptr) && r.Skip("device.types", 8) &&
             SkipStrings(r, "device.channels");
    case 5:  // camera: name, position, orientation
      return r.ReadString("camera.name", nullptr) && r.Skip("camera.pose", 7 * 4);
    default:
      return r.Fail(DecodeError::kBadValue, "descriptions.type",
                    "unknown description type " + std::to_string(type));
  }
}

bool DecodeDescription(Reader& r, const NatNetVersion& v, ModelDef* m) {
  int32_t type = 0;
  if (!r.Read("descriptions.type", &type)) return false;
  size_t end = 0;
  if (v.HasByteCounts()) {
    int32_t bytes = 0;
    if (!r.Read("descriptions.byte_count", &bytes)) return false;
    if (bytes < 0 || static_cast<size_t>(bytes) > r.remaining()) {
      return r.Fail(DecodeError::kCountOverrun, "descriptions.byte_count",
                    std::to_string(bytes) + " at offset " + std::to_string(r.offset() - 4) + ", " +
                        std::to_string(r.remaining()) + " left");
    }
    end = r.offset() + static_cast<size_t>(bytes);
  }
  if (type == 1) {
    m->rigid_bodies.emplace_back();
    if (!ReadRigidBodyDescription(r, v, &m->rigid_bodies.back())) return false;
  } else if (!v.HasByteCounts()) {
    if (!SkipDescription(r, type)) return false;
    ++m->skipped_descriptions;
  } else {
    ++m->skipped_descriptions;
    return r.Skip("descriptions", end - r.offset());
  }
  if (!v.HasByteCounts()) return true;
  if (r.offset() > end) {
    return r.Fail(DecodeError::kByteCountMismatch, "descriptions.byte_count",
                  "says the description ends at offset " + std::to_string(end) + ", it runs to " +
                      std::to_string(r.offset()));
  }
  return r.Skip("descriptions", end - r.offset());  // newer fields this decoder does not read
}

bool DecodeModelDef(Reader& r, const NatNetVersion& v, ModelDef* m) {
  m->rigid_bodies.clear();
  m->skipped_descriptions = 0;
  int32_t count = 0;
  if (!r.ReadCount("descriptions", 4, &count)) return false;
  for (int32_t i = 0; i < count; ++i) {
    if (!DecodeDescription(r, v, m)) return false;
  }
  return true;
}

bool DecodeServerInfo(Reader& r, size_t payload_bytes, ServerInfo* s) {
  if (!r.Need("app_name", kSenderBytes)) return false;
  std::array<char, kNatNetNameBytes> raw{};
  r.Read("app_name", &raw);
  s->app_name.assign(raw.data(), strnlen(raw.data(), raw.size()));
  r.Read("app_version", &s->app_version);
  std::array<uint8_t, 4> v{};
  r.Read("natnet_version", &v);
  s->natnet_version = {v[0], v[1], v[2], v[3]};
  if (!IsSupported(s->natnet_version)) {
    return r.Fail(DecodeError::kUnsupportedVersion, "natnet_version",
                  s->natnet_version.ToString() + " is not supported (3.0 to 4.x)");
  }
  s->has_connection_info = payload_bytes >= kServerInfoBytes;
  if (!s->has_connection_info) return true;
  uint8_t multicast = 0;
  r.Read("clock_frequency", &s->clock_frequency_hz);
  r.Read("data_port", &s->data_port);
  r.Read("is_multicast", &multicast);
  r.Read("multicast_group", &s->multicast_group);
  s->is_multicast = multicast != 0;
  return true;
}

const char* MessageName(uint16_t id) {
  switch (static_cast<NatNetMessage>(id)) {
    case NatNetMessage::kServerInfo:
      return "SERVERINFO";
    case NatNetMessage::kModelDef:
      return "MODELDEF";
    case NatNetMessage::kFrameOfData:
      return "FRAMEOFDATA";
    default:
      return "packet";
  }
}

bool CheckVersion(Reader& r, const NatNetVersion& v) {
  if (!v.known()) {
    return r.Fail(DecodeError::kVersionUnknown, "version",
                  "the server's NatNet version is not known yet (no SERVERINFO)");
  }
  if (!IsSupported(v)) {
    return r.Fail(DecodeError::kUnsupportedVersion, "version",
                  v.ToString() + " is not supported (3.0 to 4.x)");
  }
  return true;
}

}  // namespace

std::string NatNetVersion::ToString() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build) + "." +
         std::to_string(revision);
}

bool NatNetVersion::operator==(const NatNetVersion& o) const {
  return major == o.major && minor == o.minor && build == o.build && revision == o.revision;
}

bool IsSupported(const NatNetVersion& v) { return v.major == 3 || v.major == 4; }

NatNetVersion ParseNatNetVersion(const std::string& text) {
  if (text == "auto") return {};
  std::smatch m;
  const std::regex version("([0-9]{1,3})\\.([0-9]{1,3})(?:\\.([0-9]{1,3}))?(?:\\.([0-9]{1,3}))?");
  NatNetVersion v;
  if (std::regex_match(text, m, version)) {
    const auto part = [&](size_t i) { return m[i].matched ? std::stoi(m[i].str()) : 0; };
    v = {static_cast<uint8_t>(part(1)), static_cast<uint8_t>(part(2)),
         static_cast<uint8_t>(part(3)), static_cast<uint8_t>(part(4))};
    if (part(1) < 256 && part(2) < 256 && part(3) < 256 && part(4) < 256 && IsSupported(v)) {
      return v;
    }
  }
  throw std::invalid_argument("natnet version: expected auto or 3.x / 4.x (such as 4.1), got '" +
                              text + "'");
}

const char* ToString(DecodeError error) {
  switch (error) {
    case DecodeError::kNone:
      return "none";
    case DecodeError::kTruncated:
      return "truncated";
    case DecodeError::kCountOverrun:
      return "count_overrun";
    case DecodeError::kByteCountMismatch:
      return "byte_count_mismatch";
    case DecodeError::kBadValue:
      return "bad_value";
    case DecodeError::kUnknownMessage:
      return "unknown_message";
    case DecodeError::kUnsupportedVersion:
      return "unsupported_version";
    case DecodeError::kVersionUnknown:
      return "version_unknown";
    case DecodeError::kTrailingBytes:
      return "trailing_bytes";
  }
  return "invalid";
}

DecodeStatus DecodeNatNetPacket(const uint8_t* data, size_t size, const NatNetVersion& version,
                                NatNetPacket* out) {
  if (data == nullptr || size < kNatNetHeaderBytes) {
    return {DecodeError::kTruncated, "header: packet of " + std::to_string(size) +
                                         " bytes is shorter than the 4-byte header"};
  }
  uint16_t id = 0;
  uint16_t payload_bytes = 0;
  std::memcpy(&id, data, 2);
  std::memcpy(&payload_bytes, data + 2, 2);
  if (payload_bytes > size - kNatNetHeaderBytes) {
    return {DecodeError::kTruncated, std::string(MessageName(id)) + " header: payload size " +
                                         std::to_string(payload_bytes) + " but " +
                                         std::to_string(size - kNatNetHeaderBytes) +
                                         " bytes follow"};
  }
  Reader r(data + kNatNetHeaderBytes, payload_bytes, MessageName(id));
  out->message = static_cast<NatNetMessage>(id);
  switch (out->message) {
    case NatNetMessage::kServerInfo:
      DecodeServerInfo(r, payload_bytes, &out->server_info);
      break;
    case NatNetMessage::kModelDef:
      if (CheckVersion(r, version)) DecodeModelDef(r, version, &out->model_def);
      break;
    case NatNetMessage::kFrameOfData:
      if (CheckVersion(r, version)) DecodeFrame(r, version, &out->frame);
      break;
    case NatNetMessage::kConnect:
    case NatNetMessage::kRequest:
    case NatNetMessage::kResponse:
    case NatNetMessage::kRequestModelDef:
    case NatNetMessage::kRequestFrameOfData:
    case NatNetMessage::kMessageString:
    case NatNetMessage::kDisconnect:
    case NatNetMessage::kKeepAlive:
    case NatNetMessage::kUnrecognizedRequest:
      break;
    default:
      return {DecodeError::kUnknownMessage,
              "header: message id " + std::to_string(id) + " is not a NatNet message"};
  }
  return r.TakeStatus();
}

}  // namespace haul::mocap
