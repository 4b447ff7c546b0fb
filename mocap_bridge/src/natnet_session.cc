#include "haul/mocap_bridge/natnet_session.h"

#include <numeric>

namespace haul::mocap {
namespace {

constexpr double kMaxCaptureLatencyS = 10.0;

}  // namespace

NatNetSession::NatNetSession(const NatNetVersion& assumed_version) : version_(assumed_version) {}

uint64_t NatNetSession::dropped_total() const {
  return std::accumulate(dropped_.begin(), dropped_.end(), uint64_t{0});
}

NatNetSession::Event NatNetSession::Accept(const uint8_t* data, size_t size) {
  DecodeStatus status = DecodeNatNetPacket(data, size, version_, &packet_);
  if (!status.ok()) {
    ++dropped_[static_cast<size_t>(status.error)];
    last_error_ = std::move(status);
    return Event::kDropped;
  }
  switch (packet_.message) {
    case NatNetMessage::kServerInfo:
      version_ = packet_.server_info.natnet_version;
      has_server_info_ = true;
      return Event::kServerInfo;
    case NatNetMessage::kModelDef:
      names_.clear();
      for (const RigidBodyDescription& d : packet_.model_def.rigid_bodies) names_[d.id] = d.name;
      needs_model_def_ = false;
      has_model_def_ = true;
      return Event::kModelDef;
    case NatNetMessage::kFrameOfData:
      TakeFrame();
      return Event::kFrame;
    default:
      return Event::kIgnored;
  }
}

void NatNetSession::TakeFrame() {
  const FrameOfData& f = packet_.frame;
  ++frames_;
  frame_.frame_number = static_cast<uint64_t>(static_cast<uint32_t>(f.frame_number));
  frame_.timestamp_s = f.timestamp_s;
  const uint64_t hz = has_server_info_ ? packet_.server_info.clock_frequency_hz : 0;
  frame_.capture_latency_ns = -1;
  if (hz > 0 && f.transmit_ticks >= f.camera_mid_exposure_ticks) {
    const double ticks = static_cast<double>(f.transmit_ticks - f.camera_mid_exposure_ticks);
    const double latency_s = ticks / static_cast<double>(hz);
    // The stamps come from the network: a latency beyond any mocap system's is unknown, and
    // converting it to int64 ns could overflow.
    if (latency_s <= kMaxCaptureLatencyS) {
      frame_.capture_latency_ns = static_cast<int64_t>(latency_s * 1e9);
    }
  }
  frame_.names_known = has_model_def_;
  if (f.tracked_models_changed()) needs_model_def_ = true;
  frame_.bodies.resize(f.rigid_bodies.size());
  for (size_t i = 0; i < f.rigid_bodies.size(); ++i) {
    const RigidBodyPose& p = f.rigid_bodies[i];
    SourceBody& b = frame_.bodies[i];
    b.id = p.id;
    const auto name = names_.find(p.id);
    if (name != names_.end()) {
      b.name = name->second;  // assign reuses the string's capacity
    } else {
      b.name.clear();
      needs_model_def_ = true;
    }
    b.x = p.x;
    b.y = p.y;
    b.z = p.z;
    b.qx = p.qx;
    b.qy = p.qy;
    b.qz = p.qz;
    b.qw = p.qw;
    b.mean_error_m = p.mean_error_m;
    b.tracking_valid = p.tracking_valid();
  }
}

}  // namespace haul::mocap
