#include <linux/can/error.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "can_internal.h"
#include "haul/can/can_bus.h"

namespace haul::can {

bool CanFrame::operator==(const CanFrame& o) const {
  return id == o.id && extended == o.extended && remote == o.remote && error == o.error &&
         len == o.len && std::memcmp(data.data(), o.data.data(), len) == 0;
}

std::string ToCandump(const CanFrame& f) {
  char head[16];
  if (f.error) {
    std::snprintf(head, sizeof(head), "%08X#", f.id | CAN_ERR_FLAG);
  } else if (f.extended) {
    std::snprintf(head, sizeof(head), "%08X#", f.id);
  } else {
    std::snprintf(head, sizeof(head), "%03X#", f.id);
  }
  std::string out = head;
  if (f.remote) return out + "R";
  for (uint8_t i = 0; i < f.len && i < 8; ++i) {
    char byte[3];
    std::snprintf(byte, sizeof(byte), "%02X", f.data[i]);
    out += byte;
  }
  return out;
}

std::string CandumpLogLine(double time_s, const std::string& interface, const CanFrame& frame) {
  char stamp[32];
  std::snprintf(stamp, sizeof(stamp), "(%.6f) ", time_s);
  return stamp + interface + " " + ToCandump(frame);
}

namespace {

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool FromCandump(const std::string& text, CanFrame* frame, std::string* error) {
  const size_t hash = text.find('#');
  if (hash != 3 && hash != 8) {
    *error = "expected 3 or 8 hex digits before '#', got '" + text + "'";
    return false;
  }
  CanFrame f;
  for (size_t i = 0; i < hash; ++i) {
    const int d = HexDigit(text[i]);
    if (d < 0) {
      *error = "bad hex digit in id of '" + text + "'";
      return false;
    }
    f.id = f.id << 4 | static_cast<uint32_t>(d);
  }
  f.extended = hash == 8;
  if (f.extended && (f.id & CAN_ERR_FLAG) != 0) {
    f.error = true;
    f.extended = false;
    f.id &= CAN_ERR_MASK;
  }
  const std::string payload = text.substr(hash + 1);
  if (payload == "R") {
    f.remote = true;
  } else {
    if (payload.size() % 2 != 0 || payload.size() > 16) {
      *error = "expected 0..8 bytes as hex pairs after '#', got '" + payload + "'";
      return false;
    }
    for (size_t i = 0; i < payload.size(); i += 2) {
      const int hi = HexDigit(payload[i]);
      const int lo = HexDigit(payload[i + 1]);
      if (hi < 0 || lo < 0) {
        *error = "bad hex digit in data of '" + text + "'";
        return false;
      }
      f.data[i / 2] = static_cast<uint8_t>(hi << 4 | lo);
    }
    f.len = static_cast<uint8_t>(payload.size() / 2);
  }
  *frame = f;
  return true;
}

std::string DescribeErrorFrame(const CanFrame& f) {
  if (!f.error) return "not an error frame";
  struct Class {
    uint32_t bit;
    const char* name;
  };
  static constexpr Class kClasses[] = {
      {CAN_ERR_TX_TIMEOUT, "tx timeout"},   {CAN_ERR_LOSTARB, "lost arbitration"},
      {CAN_ERR_CRTL, "controller problem"}, {CAN_ERR_PROT, "protocol violation"},
      {CAN_ERR_TRX, "transceiver status"},  {CAN_ERR_ACK, "no ack"},
      {CAN_ERR_BUSOFF, "bus-off"},          {CAN_ERR_BUSERROR, "bus error"},
      {CAN_ERR_RESTARTED, "restarted"},
  };
  std::string out;
  for (const Class& c : kClasses) {
    if ((f.id & c.bit) == 0) continue;
    if (!out.empty()) out += ", ";
    out += c.name;
    if (c.bit == CAN_ERR_CRTL && f.len > 1) {
      char detail[16];
      std::snprintf(detail, sizeof(detail), " 0x%02X", f.data[1]);
      out += detail;
    }
  }
  return out.empty() ? "error frame with no class bits" : out;
}

namespace internal {

struct can_frame ToLinux(const CanFrame& f) {
  struct can_frame raw;
  std::memset(&raw, 0, sizeof(raw));
  raw.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if (f.remote) raw.can_id |= CAN_RTR_FLAG;
  if (f.error) raw.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  raw.len = f.len > 8 ? 8 : f.len;
  std::memcpy(raw.data, f.data.data(), raw.len);
  return raw;
}

CanFrame FromLinux(const struct can_frame& raw) {
  CanFrame f;
  f.error = (raw.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (raw.can_id & CAN_EFF_FLAG) != 0;
  f.remote = !f.error && (raw.can_id & CAN_RTR_FLAG) != 0;
  f.id = f.error ? (raw.can_id & CAN_ERR_MASK)
                 : (raw.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
  f.len = raw.len > 8 ? 8 : raw.len;
  std::memcpy(f.data.data(), raw.data, f.len);
  return f;
}

bool Passes(const CanFrame& frame, const CanBusOptions& options) {
  if (frame.error) return options.error_frames;
  if (options.filters.empty()) return true;
  if (frame.extended) return false;  // filters name 11-bit ids
  for (const CanFilter& filter : options.filters) {
    if ((frame.id & filter.mask) == (filter.id & filter.mask)) return true;
  }
  return false;
}

FdCanBus::~FdCanBus() {
  if (fd_ >= 0) close(fd_);
}

std::string ErrnoText(const std::string& bus, const std::string& call, int error_number) {
  return bus + ": " + call + ": " + std::strerror(error_number);
}

int64_t MonotonicNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace internal
}  // namespace haul::can
