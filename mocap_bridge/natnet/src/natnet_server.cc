#include "haul/natnet/natnet_server.h"

#include <algorithm>
#include <stdexcept>

#include "haul/natnet/natnet_encoder.h"
#include "haul/natnet/udp_socket.h"

namespace haul::mocap {

struct NatNetServer::Impl {
  NatNetServerOptions options;
  std::unique_ptr<UdpSocket> socket;
  std::vector<UdpEndpoint> clients;
  UdpEndpoint group;
  bool multicast = false;
  uint64_t answered = 0;
  uint64_t connects = 0;
  std::vector<uint8_t> buffer;

  void Answer(const UdpEndpoint& from) {
    NatNetPacket p;
    if (!DecodeNatNetPacket(buffer.data(), buffer.size(), options.server_info.natnet_version, &p)
             .ok()) {
      return;
    }
    switch (p.message) {
      case NatNetMessage::kConnect:
        ++connects;
        if (!multicast) Remember(from);  // a multicast server streams to the group only
        socket->SendTo(from, EncodeServerInfo(options.server_info));
        ++answered;
        break;
      case NatNetMessage::kRequestModelDef:
        socket->SendTo(from, EncodeModelDef(options.model_def, options.server_info.natnet_version));
        ++answered;
        break;
      case NatNetMessage::kKeepAlive:
        if (!multicast) Remember(from);
        break;
      case NatNetMessage::kDisconnect:
        clients.erase(std::remove(clients.begin(), clients.end(), from), clients.end());
        break;
      default:
        break;
    }
  }

  void Remember(const UdpEndpoint& from) {
    if (std::find(clients.begin(), clients.end(), from) == clients.end()) clients.push_back(from);
  }
};

NatNetServer::NatNetServer(const NatNetServerOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  uint32_t address = 0;
  if (!ParseIpv4(options.bind_address, &address)) {
    throw std::invalid_argument("natnet server: bind address: expected IPv4, got '" +
                                options.bind_address + "'");
  }
  impl_->socket = std::make_unique<UdpSocket>(address, options.command_port, false);
  ServerInfo& info = impl_->options.server_info;
  info.has_connection_info = true;
  info.data_port = options.data_port;
  if (info.clock_frequency_hz == 0) info.clock_frequency_hz = 1000000000;
  if (!options.multicast_group.empty()) {
    uint32_t group = 0;
    if (!ParseIpv4(options.multicast_group, &group)) {
      throw std::invalid_argument("natnet server: multicast group: expected IPv4, got '" +
                                  options.multicast_group + "'");
    }
    impl_->socket->SetMulticastInterface(address);
    impl_->group = {group, options.data_port};
    impl_->multicast = true;
    info.is_multicast = true;
    for (int i = 0; i < 4; ++i)
      info.multicast_group[i] = static_cast<uint8_t>(group >> (24 - 8 * i));
  }
}

NatNetServer::~NatNetServer() = default;

void NatNetServer::Poll(double timeout_s) {
  std::vector<UdpSocket*> sockets{impl_->socket.get()};
  if (WaitReadable(sockets, timeout_s) == 0) return;
  UdpEndpoint from;
  while (impl_->socket->Receive(&impl_->buffer, &from)) impl_->Answer(from);
}

int NatNetServer::Send(const std::vector<uint8_t>& packet) {
  int sent = 0;
  for (const UdpEndpoint& c : impl_->clients) sent += impl_->socket->SendTo(c, packet) ? 1 : 0;
  if (impl_->multicast) sent += impl_->socket->SendTo(impl_->group, packet) ? 1 : 0;
  return sent;
}

void NatNetServer::set_model_def(const ModelDef& model_def) {
  impl_->options.model_def = model_def;
}
size_t NatNetServer::clients() const { return impl_->clients.size(); }
uint64_t NatNetServer::requests_answered() const { return impl_->answered; }
uint64_t NatNetServer::connects() const { return impl_->connects; }
const ServerInfo& NatNetServer::server_info() const { return impl_->options.server_info; }

}  // namespace haul::mocap
