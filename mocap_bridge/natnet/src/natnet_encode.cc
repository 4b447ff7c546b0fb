#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include "haul/natnet/natnet_encoder.h"

namespace haul::mocap {
namespace {

class Writer {
 public:
  Writer(NatNetMessage message, std::vector<uint8_t>* out) : out_(out) {
    out_->clear();
    Put(static_cast<uint16_t>(message));
    Put(uint16_t{0});  // payload size, patched by Finish()
  }

  template <class T>
  void Put(const T& value) {
    const size_t at = out_->size();
    out_->resize(at + sizeof(T));
    std::memcpy(out_->data() + at, &value, sizeof(T));
  }
  void PutString(const std::string& s) {
    out_->insert(out_->end(), s.begin(), s.end());
    out_->push_back(0);
  }
  void PutFixedString(const std::string& s, size_t bytes) {
    const size_t at = out_->size();
    out_->resize(at + bytes, 0);
    std::memcpy(out_->data() + at, s.data(), std::min(s.size(), bytes - 1));
  }

  size_t size() const { return out_->size(); }
  // Reserves an int32 to be patched with the bytes written after it.
  size_t BeginByteCount() {
    Put(int32_t{0});
    return out_->size();
  }
  void EndByteCount(size_t start) {
    const int32_t bytes = static_cast<int32_t>(out_->size() - start);
    std::memcpy(out_->data() + start - 4, &bytes, 4);
  }

  void Finish() {
    const size_t payload = out_->size() - kNatNetHeaderBytes;
    if (payload > 0xFFFF) {
      throw std::length_error("natnet encoder: payload of " + std::to_string(payload) +
                              " bytes does not fit the 16-bit size in the header");
    }
    const uint16_t size16 = static_cast<uint16_t>(payload);
    std::memcpy(out_->data() + 2, &size16, 2);
  }

 private:
  std::vector<uint8_t>* out_;
};

void PutEmptySection(Writer& w, const NatNetVersion& v) {
  w.Put(int32_t{0});
  if (v.HasByteCounts()) w.Put(int32_t{0});
}

void PutRigidBody(Writer& w, const RigidBodyPose& b) {
  w.Put(b.id);
  for (float f : {b.x, b.y, b.z, b.qx, b.qy, b.qz, b.qw, b.mean_error_m}) w.Put(f);
  w.Put(b.params);
}

void PutSender(Writer& w, const std::string& name, const std::array<uint8_t, 4>& app_version,
               const NatNetVersion& v) {
  w.PutFixedString(name, kNatNetNameBytes);
  w.Put(app_version);
  w.Put(std::array<uint8_t, 4>{v.major, v.minor, v.build, v.revision});
}

}  // namespace

std::vector<uint8_t> EncodeServerInfo(const ServerInfo& info) {
  std::vector<uint8_t> out;
  Writer w(NatNetMessage::kServerInfo, &out);
  PutSender(w, info.app_name, info.app_version, info.natnet_version);
  if (info.has_connection_info) {
    w.Put(info.clock_frequency_hz);
    w.Put(info.data_port);
    w.Put(static_cast<uint8_t>(info.is_multicast ? 1 : 0));
    w.Put(info.multicast_group);
  }
  w.Finish();
  return out;
}

std::vector<uint8_t> EncodeModelDef(const ModelDef& model, const NatNetVersion& v) {
  std::vector<uint8_t> out;
  Writer w(NatNetMessage::kModelDef, &out);
  w.Put(static_cast<int32_t>(model.rigid_bodies.size()));
  for (const RigidBodyDescription& d : model.rigid_bodies) {
    w.Put(int32_t{1});  // rigid body
    const size_t start = v.HasByteCounts() ? w.BeginByteCount() : 0;
    w.PutString(d.name);
    w.Put(d.id);
    w.Put(d.parent_id);
    w.Put(d.offset_m);
    w.Put(int32_t{0});  // markers
    if (v.HasByteCounts()) w.EndByteCount(start);
  }
  w.Finish();
  return out;
}

void EncodeFrameOfData(const FrameOfData& f, const NatNetVersion& v, std::vector<uint8_t>* out) {
  Writer w(NatNetMessage::kFrameOfData, out);
  w.Put(f.frame_number);
  PutEmptySection(w, v);  // marker sets
  PutEmptySection(w, v);  // unlabeled markers
  w.Put(static_cast<int32_t>(f.rigid_bodies.size()));
  const size_t start = v.HasByteCounts() ? w.BeginByteCount() : 0;
  for (const RigidBodyPose& b : f.rigid_bodies) PutRigidBody(w, b);
  if (v.HasByteCounts()) w.EndByteCount(start);
  PutEmptySection(w, v);                         // skeletons
  if (v.HasByteCounts()) PutEmptySection(w, v);  // assets
  PutEmptySection(w, v);                         // labeled markers
  PutEmptySection(w, v);                         // force plates
  PutEmptySection(w, v);                         // devices
  w.Put(f.timecode);
  w.Put(f.timecode_subframe);
  w.Put(f.timestamp_s);
  w.Put(f.camera_mid_exposure_ticks);
  w.Put(f.camera_data_received_ticks);
  w.Put(f.transmit_ticks);
  if (v.HasByteCounts()) {
    w.Put(f.precision_timestamp_s);
    w.Put(f.precision_timestamp_fraction);
  }
  w.Put(f.params);
  w.Finish();
}

std::vector<uint8_t> EncodeFrameOfData(const FrameOfData& frame, const NatNetVersion& version) {
  std::vector<uint8_t> out;
  EncodeFrameOfData(frame, version, &out);
  return out;
}

std::vector<uint8_t> EncodeConnect(const std::string& client_name, const NatNetVersion& version) {
  std::vector<uint8_t> out;
  Writer w(NatNetMessage::kConnect, &out);
  PutSender(w, client_name, {version.major, version.minor, version.build, version.revision},
            version);
  w.Finish();
  return out;
}

std::vector<uint8_t> EncodeEmpty(NatNetMessage message) {
  std::vector<uint8_t> out;
  Writer w(message, &out);
  w.Finish();
  return out;
}

}  // namespace haul::mocap
