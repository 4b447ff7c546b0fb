// SocketCAN raw socket, in the call order of can-utils' candump.c/cansend.c.
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <time.h>

#include <algorithm>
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

  // Frames come from the kernel in batches (one recvmmsg for all that wait, up to kBatch): a
  // batch shorter than kBatch emptied the queue, so once its last frame is returned the node
  // has caught up as of that batch (TakeBatch).
  using CanBus::Receive;
  ReceiveResult Receive(CanFrame* frame, int timeout_ms, ReceiveInfo* info) override {
    *info = ReceiveInfo{};
    if (next_ == count_) {
      const ReceiveResult r = ReadBatch(timeout_ms);
      if (r != ReceiveResult::kFrame) {
        TellCaughtUp(info);
        return r;
      }
    }
    const size_t k = next_++;
    *frame = FromLinux(raw_[k]);
    info->arrival_ns = arrival_ns_[k];
    if (next_ == count_ && batch_drained_) caught_up_ns_ = batch_caught_up_ns_;
    TellCaughtUp(info);
    ++counters_.received;
    if (frame->error) ++counters_.error_frames;
    return ReceiveResult::kFrame;
  }

 private:
  static constexpr size_t kBatch = 32;

  // One system call for every frame that waits: a recvmmsg that blocks for the first (bounded
  // by SO_RCVTIMEO, set only when the timeout changes) and takes the rest without waiting.
  // Under user-mode Linux every system call costs ~0.1 ms.
  ReceiveResult ReadBatch(int timeout_ms) {
    timeout_ms = std::max(0, timeout_ms);
    if (timeout_ms > 0 && timeout_ms != receive_timeout_ms_) {
      const struct timeval tv = {timeout_ms / 1000, (timeout_ms % 1000) * 1000};
      if (setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv)) < 0) {
        last_error_ = ErrnoText(name_, "setsockopt(SO_RCVTIMEO)", errno);
        return ReceiveResult::kError;
      }
      receive_timeout_ms_ = timeout_ms;
    }
    struct mmsghdr messages[kBatch];
    struct iovec iov[kBatch];
    for (size_t i = 0; i < kBatch; ++i) {
      iov[i] = {&raw_[i], sizeof(raw_[i])};
      std::memset(&messages[i], 0, sizeof(messages[i]));
      messages[i].msg_hdr.msg_iov = &iov[i];
      messages[i].msg_hdr.msg_iovlen = 1;
      messages[i].msg_hdr.msg_control = control_[i];
      messages[i].msg_hdr.msg_controllen = sizeof(control_[i]);
    }
    const int flags = MSG_WAITFORONE | (timeout_ms == 0 ? MSG_DONTWAIT : 0);
    // Caught up as of a time read before the call, never after it: a reader preempted after
    // the call returns must not vouch for frames that arrived meanwhile.
    const int64_t before_ns = MonotonicNowNs();
    const int n = recvmmsg(fd_, messages, kBatch, flags, nullptr);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      // Empty from the call on; a timeout (SO_RCVTIMEO) means empty for timeout_ms after it.
      const bool waited = errno != EINTR && timeout_ms > 0;
      caught_up_ns_ =
          waited ? std::min<int64_t>(MonotonicNowNs(), before_ns + int64_t{timeout_ms} * 1000000)
                 : before_ns;
      return ReceiveResult::kTimeout;
    }
    if (n <= 0) {
      last_error_ = ErrnoText(name_, "recvmmsg", n < 0 ? errno : EIO);
      return ReceiveResult::kError;
    }
    return TakeBatch(messages, static_cast<size_t>(n), before_ns);
  }

  // Checks the records and turns the kernel's receive times (CLOCK_REALTIME) into monotonic.
  // A batch shorter than kBatch emptied the queue when the call returned: after the call began
  // and after its last frame arrived, both read before the return.
  ReceiveResult TakeBatch(struct mmsghdr* messages, size_t n, int64_t before_ns) {
    const int64_t read_ns = MonotonicNowNs();
    struct timespec real_now;
    clock_gettime(CLOCK_REALTIME, &real_now);
    const int64_t real_minus_mono = ToNs(real_now) - read_ns;
    for (size_t i = 0; i < n; ++i) {
      if (messages[i].msg_len != sizeof(raw_[i])) {
        last_error_ = name_ + ": recvmmsg: short record";
        return ReceiveResult::kError;
      }
      arrival_ns_[i] = read_ns;
      for (struct cmsghdr* c = CMSG_FIRSTHDR(&messages[i].msg_hdr); c != nullptr;
           c = CMSG_NXTHDR(&messages[i].msg_hdr, c)) {
        if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
        struct timespec stamp;
        std::memcpy(&stamp, CMSG_DATA(c), sizeof(stamp));
        arrival_ns_[i] = std::min(read_ns, ToNs(stamp) - real_minus_mono);
      }
    }
    count_ = n;
    next_ = 0;
    batch_drained_ = n < kBatch;
    batch_caught_up_ns_ = std::max(before_ns, arrival_ns_[n - 1]);
    return ReceiveResult::kFrame;
  }

  void TellCaughtUp(ReceiveInfo* info) const {
    info->drained = caught_up_ns_ >= 0;
    info->drained_ns = caught_up_ns_;
  }

  static int64_t ToNs(const struct timespec& t) {
    return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
  }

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
    const int on = 1;  // the kernel's receive time on every frame: ReceiveInfo::arrival_ns
    if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) < 0) {
      throw CanError(ErrnoText(name_, "setsockopt(SO_TIMESTAMPNS)", errno));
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

  int receive_timeout_ms_ = 0;  // SO_RCVTIMEO in force (0: none yet)
  struct can_frame raw_[kBatch];
  int64_t arrival_ns_[kBatch] = {};
  alignas(struct cmsghdr) char control_[kBatch][CMSG_SPACE(sizeof(struct timespec))];
  size_t count_ = 0, next_ = 0;  // the batch read, and the next frame of it to return
  bool batch_drained_ = false;
  int64_t batch_caught_up_ns_ = 0;  // when the last drained batch's queue was empty
  int64_t caught_up_ns_ = -1;       // ReceiveInfo::drained_ns
};

}  // namespace

std::unique_ptr<CanBus> OpenSocketCan(const std::string& interface, const CanBusOptions& options) {
  return std::make_unique<SocketCanBus>(interface, options);
}

}  // namespace haul::can::internal
