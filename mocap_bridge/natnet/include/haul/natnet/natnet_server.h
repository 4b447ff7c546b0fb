#pragma once
// A minimal NatNet server, standing in for Motive: answers CONNECT with SERVERINFO and
// REQUEST_MODELDEF with MODELDEF on its command port. Without a multicast group it remembers
// the clients that CONNECT (or send keep-alives) and sends them the frames; with one, it sends
// the frames to the group only.
// Used by haul-natnet-replay and by the plant simulator. Not thread-safe: one thread polls and
// sends.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haul/natnet/natnet.h"

namespace haul::mocap {

struct NatNetServerOptions {
  std::string bind_address = "127.0.0.1";  // IPv4 address the command socket binds to
  uint16_t command_port = 1510;
  uint16_t data_port = 1511;    // sent in SERVERINFO; multicast frames go to group:data_port
  std::string multicast_group;  // empty: unicast only
  ServerInfo server_info;       // app name and NatNet version (connection fields are filled in)
  ModelDef model_def;           // what REQUEST_MODELDEF is answered with
};

class NatNetServer {
 public:
  // Binds the command socket. Throws std::runtime_error naming the address and port.
  explicit NatNetServer(const NatNetServerOptions& options);
  ~NatNetServer();
  NatNetServer(const NatNetServer&) = delete;
  NatNetServer& operator=(const NatNetServer&) = delete;

  // Answers the requests that arrive within `timeout_s` (0: only those already waiting).
  void Poll(double timeout_s);
  // Sends one packet (a FRAMEOFDATA) to every client and to the group. Returns how many
  // destinations it went to.
  int Send(const std::vector<uint8_t>& packet);
  void set_model_def(const ModelDef& model_def);

  size_t clients() const;     // unicast clients
  uint64_t connects() const;  // CONNECT requests received
  uint64_t requests_answered() const;
  const ServerInfo& server_info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haul::mocap
