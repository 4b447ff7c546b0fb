#pragma once
// Shared by the transports: the Linux `struct can_frame` wire record and filtering.

#include <linux/can.h>

#include <atomic>

#include "haul/can/can_bus.h"

namespace haul::can::internal {

struct can_frame ToLinux(const CanFrame& frame);
CanFrame FromLinux(const struct can_frame& raw);
// SocketCAN's CAN_RAW_FILTER semantics, for transports that filter in userspace.
bool Passes(const CanFrame& frame, const CanBusOptions& options);
// "socketcan:vcan0: bind: No such device" from the bus name, the call and errno.
std::string ErrnoText(const std::string& bus, const std::string& call, int error_number);
// CLOCK_MONOTONIC (steady_clock) now, in ns: the clock of ReceiveInfo.
int64_t MonotonicNowNs();

// CanBusCounters that a sending and a receiving thread may bump at the same time.
struct AtomicCounters {
  std::atomic<uint64_t> sent{0};
  std::atomic<uint64_t> back_pressure{0};
  std::atomic<uint64_t> send_errors{0};
  std::atomic<uint64_t> received{0};
  std::atomic<uint64_t> error_frames{0};
  std::atomic<uint64_t> receive_overruns{0};

  CanBusCounters Snapshot() const {
    return {sent.load(),     back_pressure.load(), send_errors.load(),
            received.load(), error_frames.load(),  receive_overruns.load()};
  }
};

// What the SocketCAN and unixbus transports share: their name, last error and counters, and
// a file descriptor they own (closed here; -1 for none).
class FdCanBus : public CanBus {
 public:
  FdCanBus(std::string name, std::string interface) : name_(name), interface_(interface) {}
  ~FdCanBus() override;

  std::string Name() const override { return name_; }
  std::string InterfaceName() const override { return interface_; }
  std::string last_error() const override { return last_error_; }
  CanBusCounters counters() const override { return counters_.Snapshot(); }

 protected:
  const std::string name_;
  const std::string interface_;
  int fd_ = -1;
  std::string last_error_;
  AtomicCounters counters_;
};

}  // namespace haul::can::internal
