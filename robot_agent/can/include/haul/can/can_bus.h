#pragma once
// haul::can: one small interface to a CAN bus, with three transports behind it.
//
//   auto bus = haul::can::OpenCanBus("socketcan:vcan0", options);  // filters, buffer
//   bus->Send(frame);                       // never blocks
//   bus->Receive(&frame, /*timeout_ms=*/20);
//   bus->Receive(&frame, 20, &info);        // and when it arrived, and whether more wait
//
// Bus names (the `spec` of OpenCanBus):
//   socketcan:IFACE  Linux SocketCAN raw socket bound to IFACE (can0 on a robot, vcan0 in
//                    hardware-in-the-loop tests). A bare name without a colon ("can0") means
//                    the same.
//   unixbus:NAME     A userspace virtual bus for hosts whose kernel has no CAN: every process
//                    that opens the same NAME on one host is a node. The bus is one ring of
//                    kUnixBusCapacity frames in a shared file, $HAUL_UNIXBUS_DIR/NAME/ring
//                    (default /dev/shm/haul-unixbus/NAME/ring), which every node writes to and
//                    reads from at its own pace, so, as on a bus, every node sees every frame
//                    except its own, in one order, and a sender never waits for a reader. A
//                    node that falls more than the ring behind loses the oldest frames
//                    (counted as receive_overruns), as a CAN controller's overrun would; no
//                    sysctl or socket queue limits it. Each frame carries the time it was put
//                    on the bus. There are no error frames.
//   memory           (MemoryCanHub below) an in-process bus for unit tests.
//
// Threading: one thread may Send while another Receives on the same bus; two threads must not
// Receive on one bus. Nothing here throws after construction.

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace haul::can {

// One classic CAN frame (no CAN FD).
struct CanFrame {
  uint32_t id = 0;        // 11-bit (or 29-bit when `extended`) arbitration id, no flag bits
  bool extended = false;  // 29-bit id
  bool remote = false;    // RTR frame
  bool error = false;     // a SocketCAN error frame: `id` holds the CAN_ERR_* class bits
  uint8_t len = 0;        // 0..8 data bytes
  std::array<uint8_t, 8> data{};

  bool operator==(const CanFrame& o) const;
  bool operator!=(const CanFrame& o) const { return !(*this == o); }
};

// candump's log form of a frame: "02D#000020C00000803E" ("02D#R" for RTR, 8 hex digits for
// extended ids, "20000004#..." with the error flag for error frames).
std::string ToCandump(const CanFrame& frame);
// One line of `candump -l` output: "(0.000000) can0 02D#000020C00000803E".
std::string CandumpLogLine(double time_s, const std::string& interface, const CanFrame& frame);
// Parses ToCandump's form back; false (and `error` says why) when `text` is not one.
bool FromCandump(const std::string& text, CanFrame* frame, std::string* error);
// What an error frame means ("bus-off", "controller problem 0x04", ...), for logs.
std::string DescribeErrorFrame(const CanFrame& frame);

// A frame passes when (frame.id & mask) == (id & mask), as SocketCAN's CAN_RAW_FILTER.
// Filters apply to data and remote frames with 11-bit ids; error frames are governed by
// CanBusOptions::error_frames.
struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
};

// The ring size of a unixbus: a reader may fall this many frames behind without losing any
// (about 2 s of the simulated team's traffic under a 6000 frames/s flood).
inline constexpr uint32_t kUnixBusCapacity = 16384;

struct CanBusOptions {
  std::vector<CanFilter> filters;  // empty: receive every frame
  bool error_frames = true;        // deliver error frames (SocketCAN: CAN_ERR_MASK of all classes)
  int receive_buffer_bytes = 0;    // SO_RCVBUF; 0 keeps the system default
};

// What a Receive knows besides the frame. Times are CLOCK_MONOTONIC ns (steady_clock).
struct ReceiveInfo {
  // When the frame reached this node: the kernel's receive time on SocketCAN (SO_TIMESTAMPNS),
  // the time it was put on the bus on a unixbus, the time it was queued on a MemoryCanHub.
  // -1 when no frame was returned.
  int64_t arrival_ns = -1;
  // The last time this node had caught up with the bus (found nothing more waiting): every
  // frame that reached it by `drained_ns` has been returned or dropped by the filters. It moves
  // on each time the reader catches up, so on a busy bus read fast enough it stays fresh, and
  // it ages while the reader is behind: a reader cannot say a node fell silent after it, only
  // that it has not caught up. `drained` false: not caught up once since the bus was opened.
  bool drained = false;
  int64_t drained_ns = -1;
};

enum class SendResult {
  kOk,
  kBackPressure,  // the transmit queue is full (ENOBUFS/EAGAIN): the frame was dropped
  kError,         // any other failure; last_error() says what
};

enum class ReceiveResult {
  kFrame,    // *frame holds a frame
  kTimeout,  // nothing within the timeout
  kError,    // the bus failed; last_error() says what
};

struct CanBusCounters {
  uint64_t sent = 0;
  uint64_t back_pressure = 0;  // frames dropped because a queue was full
  uint64_t send_errors = 0;
  uint64_t received = 0;
  uint64_t error_frames = 0;
  uint64_t receive_overruns = 0;  // frames this node never read: it fell too far behind
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Queues one frame for the bus without blocking.
  virtual SendResult Send(const CanFrame& frame) = 0;
  // Waits up to `timeout_ms` (0: poll) for the next frame that passes the filters; `info`
  // says when it arrived and whether the queue is now empty.
  virtual ReceiveResult Receive(CanFrame* frame, int timeout_ms, ReceiveInfo* info) = 0;
  ReceiveResult Receive(CanFrame* frame, int timeout_ms) {
    ReceiveInfo unused;
    return Receive(frame, timeout_ms, &unused);
  }
  // The bus's name as given to OpenCanBus, e.g. "socketcan:vcan0".
  virtual std::string Name() const = 0;
  // The interface name for candump-style logs ("vcan0", "unixbus:sim").
  virtual std::string InterfaceName() const = 0;
  // What the last kError was about, naming the bus and the call.
  virtual std::string last_error() const = 0;
  virtual CanBusCounters counters() const = 0;
};

// Thrown by OpenCanBus: names the spec and what failed ("socketcan:can9: bind: No such device").
class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Opens the bus named by `spec` (see the top of this file). Throws CanError.
std::unique_ptr<CanBus> OpenCanBus(const std::string& spec, const CanBusOptions& options = {});

// The transport and name of a spec without opening it: {"socketcan", "vcan0"}. Throws CanError
// for an unknown transport or an empty name.
struct CanBusSpec {
  std::string transport;  // "socketcan" or "unixbus"
  std::string name;
};
CanBusSpec ParseCanBusSpec(const std::string& spec);

// An in-process bus for tests: every endpoint sees every frame sent by the others (not its
// own), filters apply per endpoint. Receive never sleeps: with nothing queued it times out at
// once, so tests stay in control of time. The hub must outlive its endpoints.
class MemoryCanHub {
 public:
  MemoryCanHub() = default;
  MemoryCanHub(const MemoryCanHub&) = delete;
  MemoryCanHub& operator=(const MemoryCanHub&) = delete;

  std::unique_ptr<CanBus> Connect(const CanBusOptions& options = {});
  // Makes every endpoint's Send report kBackPressure while true.
  void SetBackPressure(bool on);

  class Endpoint;

 private:
  friend class Endpoint;
  void Deliver(const Endpoint* from, const CanFrame& frame);
  void Detach(const Endpoint* endpoint);

  std::mutex mutex_;
  std::vector<Endpoint*> endpoints_;
  bool back_pressure_ = false;
};

}  // namespace haul::can
