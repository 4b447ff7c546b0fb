// SocketCAN raw socket, in the call order of can-utils' candump.c/cansend.c.
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "can_internal.h"
#include "transports.h"

namespace haul::can::internal {
namespace {

class SocketCanBus final : public FdCanBus {
 public:
  SocketCanBus(const std::string& interface, const CanBusOptions& options)
      : FdCanBus("socketcan:" + interface, interface) {
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd_ < 0) {
      throw CanError(ErrnoText(name_, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno) +
                     " (no SocketCAN in this kernel? try unixbus:NAME)");
    }
    Configure(options);  // a throw here still closes fd_: the base is constructed
    Bind();
  }

  SendResult Send(const CanFrame& frame) override {
    const struct can_frame raw = ToLinux(frame);
    const ssize_t n = send(fd_, &raw, sizeof(raw), MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof(raw))) {
      ++counters_.sent;
      return SendResult::kOk;
    }
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
      ++counters_.back_pressure;  // the interface queue is full: drop, the next period resends
      return SendResult::kBackPressure;
    }
    ++counters_.send_errors;
    last_error_ = n < 0 ? ErrnoText(name_, "send", errno) : name_ + ": send: short write";
    return SendResult::kError;
  }

  ReceiveResult Receive(CanFrame* frame, int timeout_ms) override {
    struct can_frame raw;
    const ReceiveResult r = ReceiveRecord(&raw, timeout_ms);
    if (r != ReceiveResult::kFrame) return r;
    *frame = FromLinux(raw);
    ++counters_.received;
    if (frame->error) ++counters_.error_frames;
    return r;
  }

 private:
  void Configure(const CanBusOptions& options) {
    std::vector<struct can_filter> filters;
    for (const CanFilter& f : options.filters) {
      // CAN_EFF_FLAG in the mask: only 11-bit frames match, as our ids are 11-bit.
      filters.push_back({f.id & CAN_SFF_MASK, (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG});
    }
    if (!filters.empty() &&
        setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(struct can_filter))) < 0) {
      throw CanError(ErrnoText(name_, "setsockopt(CAN_RAW_FILTER)", errno));
    }
    const can_err_mask_t err_mask = options.error_frames ? CAN_ERR_MASK : 0;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
      throw CanError(ErrnoText(name_, "setsockopt(CAN_RAW_ERR_FILTER)", errno));
    }
    if (options.receive_buffer_bytes > 0 &&
        setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes,
                   sizeof(options.receive_buffer_bytes)) < 0) {
      throw CanError(ErrnoText(
          name_, "setsockopt(SO_RCVBUF=" + std::to_string(options.receive_buffer_bytes) + ")",
          errno));
    }
  }

  void Bind() {
    if (interface_.size() >= IFNAMSIZ) {
      throw CanError(name_ + ": interface name longer than " + std::to_string(IFNAMSIZ - 1) +
                     " characters");
    }
    struct ifreq ifr;
    std::memset(&ifr, 0, sizeof(ifr));
    std::strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
    if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
      throw CanError(ErrnoText(name_, "ioctl(SIOCGIFINDEX)", errno) + " (is the interface up?)");
    }
    struct sockaddr_can addr;
    std::memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd_, reinterpret_cast<struct sockaddr*>(&addr), sizeof(addr)) < 0) {
      throw CanError(ErrnoText(name_, "bind", errno));
    }
  }
};

}  // namespace

std::unique_ptr<CanBus> OpenSocketCan(const std::string& interface, const CanBusOptions& options) {
  return std::make_unique<SocketCanBus>(interface, options);
}

}  // namespace haul::can::internal
