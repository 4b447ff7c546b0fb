#pragma once
// A UDP/IPv4 socket (RAII, non-blocking reads through poll) and IPv4 addresses as text: the
// transport under NatNet, for the NatNet server here (natnet_server.h) and the bridge's live
// NatNet client (mocap_bridge/src/natnet_source.cc).

#include <netinet/in.h>

#include <cstdint>
#include <string>
#include <vector>

namespace haul::mocap {

// "127.0.0.1" <-> host-order address; ParseIpv4 returns false on anything else.
bool ParseIpv4(const std::string& text, uint32_t* address);
std::string FormatIpv4(uint32_t address);

struct UdpEndpoint {
  uint32_t address = 0;  // host byte order
  uint16_t port = 0;
  bool operator==(const UdpEndpoint& o) const { return address == o.address && port == o.port; }
  std::string ToString() const;
};

class UdpSocket {
 public:
  // Binds to address:port (port 0: any). `reuse`: SO_REUSEADDR, for a shared multicast port.
  // Throws std::runtime_error naming the address, port and errno text.
  UdpSocket(uint32_t address, uint16_t port, bool reuse);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // Joins `group` on interface `interface_address`; throws like the constructor.
  void JoinMulticast(uint32_t group, uint32_t interface_address);
  // For sending to a group: the interface and TTL.
  void SetMulticastInterface(uint32_t interface_address);

  bool SendTo(const UdpEndpoint& to, const uint8_t* data, size_t size);
  bool SendTo(const UdpEndpoint& to, const std::vector<uint8_t>& bytes) {
    return SendTo(to, bytes.data(), bytes.size());
  }
  // One datagram into `buffer` (resized to it); false when none is waiting.
  bool Receive(std::vector<uint8_t>* buffer, UdpEndpoint* from);
  int fd() const { return fd_; }
  UdpEndpoint local() const;

 private:
  int fd_ = -1;
};

// Waits until one of the sockets is readable or `timeout_s` passes; returns the readable ones'
// indices as a bit mask (0 on timeout or EINTR).
unsigned WaitReadable(const std::vector<UdpSocket*>& sockets, double timeout_s);

}  // namespace haul::mocap
