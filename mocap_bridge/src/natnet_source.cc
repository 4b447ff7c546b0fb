// The live NatNet client: CONNECT until SERVERINFO arrives, REQUEST_MODELDEF until the names
// are known, keep-alives in unicast, and a reconnect when the stream stalls.

#include <stdexcept>

#include "haul/natnet/natnet_encoder.h"
#include "haul/natnet/udp_socket.h"
#include "sources_internal.h"

namespace haul::mocap {
namespace {

constexpr int64_t kRequestRetryNs = 1000000000;  // CONNECT / REQUEST_MODELDEF retry period
const NatNetVersion kClientVersion{4, 1, 0, 0};

uint32_t Address(const std::string& key, const std::string& text) {
  uint32_t a = 0;
  if (!ParseIpv4(text, &a)) {
    throw std::invalid_argument(key + ": expected an IPv4 address, got '" + text + "'");
  }
  return a;
}

class NatNetUdpSource final : public FrameSource {
 public:
  NatNetUdpSource(const SourceSpec& spec, const SourceOptions& o)
      : options_(o),
        unicast_(spec.kind == SourceSpec::Kind::kNatNetUnicast),
        session_(ParseNatNetVersion(o.mocap.natnet_version)),
        server_{
            Address(unicast_ && !spec.argument.empty() ? "--source host" : "mocap.server_address",
                    unicast_ && !spec.argument.empty() ? spec.argument : o.mocap.server_address),
            static_cast<uint16_t>(o.mocap.command_port)} {
    const uint32_t local = Address("mocap.local_address", o.mocap.local_address);
    const uint16_t data_port = static_cast<uint16_t>(o.mocap.data_port);
    if (unicast_) {
      // One socket for commands and data: Motive answers, and streams, to where CONNECT came from.
      data_ = std::make_unique<UdpSocket>(local, data_port, false);
    } else {
      data_ = std::make_unique<UdpSocket>(0, data_port, true);
      data_->JoinMulticast(Address("mocap.multicast_group", o.mocap.multicast_group), local);
      command_ = std::make_unique<UdpSocket>(local, 0, false);
    }
    Log("listening on " + data_->local().ToString() + (unicast_ ? " (unicast" : " (multicast ") +
        (unicast_ ? "" : o.mocap.multicast_group) + "), NatNet server " + server_.ToString());
  }

  Status Next(double timeout_s) override {
    const int64_t deadline = MonoNowNs() + static_cast<int64_t>(timeout_s * 1e9);
    for (;;) {
      if (options_.stop_requested && options_.stop_requested()) return Status::kStopped;
      const int64_t now = MonoNowNs();
      SendRequests(now);
      if (now >= deadline) return Status::kTimeout;
      const double wait_s = std::min(0.1, static_cast<double>(deadline - now) * 1e-9);
      std::vector<UdpSocket*> sockets{data_.get()};
      if (command_) sockets.push_back(command_.get());
      const unsigned ready = WaitReadable(sockets, wait_s);
      for (size_t i = 0; i < sockets.size(); ++i) {
        if ((ready & (1u << i)) && Drain(*sockets[i])) {
          return Status::kFrame;
        }
      }
    }
  }

  const SourceFrame& frame() const override { return session_.frame(); }
  int64_t received_mono_ns() const override { return received_ns_; }
  SourceCounters counters() const override {
    SourceCounters c = SessionCounters(session_);
    c.superseded = superseded_;
    return c;
  }
  const char* kind() const override { return "natnet"; }

 private:
  void Log(const std::string& line) {
    if (options_.log) options_.log(line);
  }

  UdpSocket& command_socket() { return command_ ? *command_ : *data_; }

  // Reads everything waiting; true when it held a frame. When several frames are queued (the
  // bridge fell behind: a loaded host, a burst after a stall) only the newest is kept and the
  // older ones are counted as superseded: publishing a backlog would feed the planner poses that
  // are old but look fresh, since it ages a frame by when it arrives.
  bool Drain(UdpSocket& socket) {
    UdpEndpoint from;
    bool got_frame = false;
    while (socket.Receive(&buffer_, &from)) {
      const int64_t now = MonoNowNs();
      const NatNetSession::Event e = session_.Accept(buffer_.data(), buffer_.size());
      if (e == NatNetSession::Event::kFrame) {
        if (got_frame) ++superseded_;
        got_frame = true;
        received_ns_ = now;
        last_frame_ns_ = now;
        if (stalled_) Log("stream resumed");
        stalled_ = false;
      } else if (e == NatNetSession::Event::kServerInfo) {
        Log("server " + session_.server_info().app_name + " speaks NatNet " +
            session_.version().ToString());
      } else if (e == NatNetSession::Event::kModelDef) {
        Log("model definitions: " + std::to_string(session_.names().size()) + " rigid bodies");
      } else if (e == NatNetSession::Event::kDropped && session_.dropped_total() <= 10) {
        Log("dropped a packet from " + from.ToString() + ": " + session_.last_error().message);
      }
    }
    return got_frame;
  }

  void SendRequests(int64_t now) {
    if (!session_.has_server_info() && now - last_connect_ns_ >= kRequestRetryNs) {
      command_socket().SendTo(server_, EncodeConnect("haul-mocap-bridge", kClientVersion));
      last_connect_ns_ = now;
    }
    if (session_.needs_model_def() && session_.version().known() &&
        now - last_modeldef_ns_ >= kRequestRetryNs) {
      command_socket().SendTo(server_, EncodeEmpty(NatNetMessage::kRequestModelDef));
      last_modeldef_ns_ = now;
    }
    if (unicast_ && now - last_keepalive_ns_ >= options_.mocap.keepalive_interval_s * 1e9) {
      command_socket().SendTo(server_, EncodeEmpty(NatNetMessage::kKeepAlive));
      last_keepalive_ns_ = now;
    }
    CheckStall(now);
  }

  void CheckStall(int64_t now) {
    const int64_t since = now - (last_frame_ns_ != 0 ? last_frame_ns_ : start_ns_);
    if (stalled_ || since < options_.mocap.stream_timeout_s * 1e9) return;
    stalled_ = true;
    Log("no frame for " + std::to_string(static_cast<double>(since) * 1e-9) + " s" +
        (unicast_ ? "; connecting again" : ""));
    if (unicast_) {
      command_socket().SendTo(server_, EncodeConnect("haul-mocap-bridge", kClientVersion));
      last_connect_ns_ = now;
    }
  }

  SourceOptions options_;
  bool unicast_;
  NatNetSession session_;
  UdpEndpoint server_;
  std::unique_ptr<UdpSocket> data_;
  std::unique_ptr<UdpSocket> command_;  // multicast only; unicast uses data_ for both
  std::vector<uint8_t> buffer_;
  int64_t start_ns_ = MonoNowNs();
  int64_t received_ns_ = 0;
  uint64_t superseded_ = 0;
  int64_t last_frame_ns_ = 0;
  int64_t last_connect_ns_ = 0;
  int64_t last_modeldef_ns_ = 0;
  int64_t last_keepalive_ns_ = 0;
  bool stalled_ = false;
};

}  // namespace

std::unique_ptr<FrameSource> MakeNatNetSource(const SourceSpec& spec, const SourceOptions& o) {
  return std::make_unique<NatNetUdpSource>(spec, o);
}

}  // namespace haul::mocap
