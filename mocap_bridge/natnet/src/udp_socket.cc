#include "haul/natnet/udp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace haul::mocap {
namespace {

sockaddr_in ToSockaddr(uint32_t address, uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(address);
  a.sin_port = htons(port);
  return a;
}

[[noreturn]] void Throw(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

bool ParseIpv4(const std::string& text, uint32_t* address) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  *address = ntohl(a.s_addr);
  return true;
}

std::string FormatIpv4(uint32_t address) {
  in_addr a{};
  a.s_addr = htonl(address);
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, text, sizeof(text));
  return text;
}

std::string UdpEndpoint::ToString() const {
  return FormatIpv4(address) + ":" + std::to_string(port);
}

UdpSocket::UdpSocket(uint32_t address, uint16_t port, bool reuse) {
  const std::string where = "udp socket " + UdpEndpoint{address, port}.ToString();
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) Throw(where + ": socket");
  const int one = 1;
  if (reuse) ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  const int buffer = 1 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof(buffer));
  const sockaddr_in a = ToSockaddr(address, port);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    const int saved = errno;
    ::close(fd_);
    errno = saved;
    Throw(where + ": bind");
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpSocket::JoinMulticast(uint32_t group, uint32_t interface_address) {
  ip_mreq m{};
  m.imr_multiaddr.s_addr = htonl(group);
  m.imr_interface.s_addr = htonl(interface_address);
  if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof(m)) != 0) {
    Throw("udp socket: join multicast group " + FormatIpv4(group) + " on " +
          FormatIpv4(interface_address));
  }
}

void UdpSocket::SetMulticastInterface(uint32_t interface_address) {
  in_addr a{};
  a.s_addr = htonl(interface_address);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &a, sizeof(a)) != 0) {
    Throw("udp socket: multicast interface " + FormatIpv4(interface_address));
  }
  const unsigned char loop = 1;
  ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
}

bool UdpSocket::SendTo(const UdpEndpoint& to, const uint8_t* data, size_t size) {
  const sockaddr_in a = ToSockaddr(to.address, to.port);
  return ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) ==
         static_cast<ssize_t>(size);
}

bool UdpSocket::Receive(std::vector<uint8_t>* buffer, UdpEndpoint* from) {
  buffer->resize(65536);
  sockaddr_in a{};
  socklen_t length = sizeof(a);
  const ssize_t n =
      ::recvfrom(fd_, buffer->data(), buffer->size(), 0, reinterpret_cast<sockaddr*>(&a), &length);
  if (n < 0) {
    buffer->clear();
    return false;
  }
  buffer->resize(static_cast<size_t>(n));
  if (from != nullptr) *from = {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
  return true;
}

UdpEndpoint UdpSocket::local() const {
  sockaddr_in a{};
  socklen_t length = sizeof(a);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &length);
  return {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

unsigned WaitReadable(const std::vector<UdpSocket*>& sockets, double timeout_s) {
  pollfd fds[4] = {};
  const size_t n = std::min<size_t>(sockets.size(), 4);
  for (size_t i = 0; i < n; ++i) fds[i] = {sockets[i]->fd(), POLLIN, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(timeout_s * 1000.0 + 0.999);
  if (::poll(fds, n, ms) <= 0) return 0;
  unsigned mask = 0;
  for (size_t i = 0; i < n; ++i) {
    if (fds[i].revents & POLLIN) mask |= 1u << i;
  }
  return mask;
}

}  // namespace haul::mocap
