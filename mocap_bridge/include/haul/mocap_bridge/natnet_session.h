#pragma once
// The client side of a NatNet stream, without I/O: feeds packets through the decoder, learns
// the server's version and clock from SERVERINFO and the rigid-body names from MODELDEF, and
// turns each FRAMEOFDATA into a SourceFrame. Bad packets are dropped and counted by reason;
// Accept() never throws and never allocates once its buffers are warm (names aside).
// Not thread-safe: one session per receiving thread.

#include <array>
#include <cstdint>
#include <unordered_map>

#include "haul/mocap_bridge/source_frame.h"
#include "haul/natnet/natnet.h"

namespace haul::mocap {

class NatNetSession {
 public:
  enum class Event { kIgnored, kFrame, kServerInfo, kModelDef, kDropped };

  // `assumed_version` decodes frames until a SERVERINFO says otherwise (replays of captures
  // without one); leave it unknown ({}) to wait for SERVERINFO.
  explicit NatNetSession(const NatNetVersion& assumed_version = {});

  Event Accept(const uint8_t* data, size_t size);

  // The last frame (valid after kFrame until the next Accept).
  const SourceFrame& frame() const { return frame_; }
  // Why the last kDropped packet was dropped.
  const DecodeStatus& last_error() const { return last_error_; }
  uint64_t dropped(DecodeError reason) const { return dropped_[static_cast<size_t>(reason)]; }
  uint64_t dropped_total() const;
  uint64_t frames() const { return frames_; }

  const NatNetVersion& version() const { return version_; }
  bool has_server_info() const { return has_server_info_; }
  const ServerInfo& server_info() const { return packet_.server_info; }
  // True until a MODELDEF arrived, and again after a frame says the tracked models changed or
  // holds an id no MODELDEF named: the client should send REQUEST_MODELDEF.
  bool needs_model_def() const { return needs_model_def_; }
  bool has_model_def() const { return has_model_def_; }  // a MODELDEF arrived at least once
  const std::unordered_map<int32_t, std::string>& names() const { return names_; }

 private:
  void TakeFrame();

  NatNetVersion version_;
  NatNetPacket packet_;
  SourceFrame frame_;
  DecodeStatus last_error_;
  std::array<uint64_t, kDecodeErrorCount> dropped_{};
  uint64_t frames_ = 0;
  bool has_server_info_ = false;
  bool needs_model_def_ = true;
  bool has_model_def_ = false;
  std::unordered_map<int32_t, std::string> names_;
};

}  // namespace haul::mocap
