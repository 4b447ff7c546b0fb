#pragma once
// Shared by the transports: the Linux `struct can_frame` wire record and filtering.

#include <linux/can.h>

#include <atomic>

#include "haul/robot_agent/can_bus.h"

namespace haul::can::internal {

struct can_frame ToLinux(const CanFrame& frame);
CanFrame FromLinux(const struct can_frame& raw);
// SocketCAN's CAN_RAW_FILTER semantics, for transports that filter in userspace.
bool Passes(const CanFrame& frame, const CanBusOptions& options);
// "socketcan:vcan0: bind: No such device" from the bus name, the call and errno.
std::string ErrnoText(const std::string& bus, const std::string& call, int error_number);

// CanBusCounters that a sending and a receiving thread may bump at the same time.
struct AtomicCounters {
  std::atomic<uint64_t> sent{0};
  std::atomic<uint64_t> back_pressure{0};
  std::atomic<uint64_t> send_errors{0};
  std::atomic<uint64_t> received{0};
  std::atomic<uint64_t> error_frames{0};

  CanBusCounters Snapshot() const {
    return {sent.load(), back_pressure.load(), send_errors.load(), received.load(),
            error_frames.load()};
  }
};

// What the SocketCAN and unixbus transports share: a non-blocking socket that carries one
// `struct can_frame` per read, its name, last error and counters. Owns `fd` (closed here).
class FdCanBus : public CanBus {
 public:
  FdCanBus(std::string name, std::string interface) : name_(name), interface_(interface) {}
  ~FdCanBus() override;

  std::string Name() const override { return name_; }
  std::string InterfaceName() const override { return interface_; }
  std::string last_error() const override { return last_error_; }
  CanBusCounters counters() const override { return counters_.Snapshot(); }

 protected:
  // Waits up to `timeout_ms` for one record: kFrame with *raw filled, kTimeout, or kError
  // with last_error_ naming the call.
  ReceiveResult ReceiveRecord(struct can_frame* raw, int timeout_ms);

  const std::string name_;
  const std::string interface_;
  int fd_ = -1;
  int receive_timeout_ms_ = 0;  // SO_RCVTIMEO in force (0: none yet)
  std::string last_error_;
  AtomicCounters counters_;
};

}  // namespace haul::can::internal
