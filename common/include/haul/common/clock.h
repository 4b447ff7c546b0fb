#pragma once
// Clocks are passed in, never read from globals, so tests can drive time by hand.

#include <atomic>
#include <cstdint>

namespace haul {

// a - b in ns, saturated at the int64 range instead of overflowing: for stamps from another
// process or machine, which may be anything.
inline int64_t SaturatingSubNs(int64_t a, int64_t b) {
  int64_t out = 0;
  if (!__builtin_sub_overflow(a, b, &out)) return out;
  return b < 0 ? INT64_MAX : INT64_MIN;
}

class Clock {
 public:
  virtual ~Clock() = default;
  // Nanoseconds since this clock's epoch. Monotonic clocks never go back.
  virtual int64_t NowNs() const = 0;
  double NowS() const { return static_cast<double>(NowNs()) * 1e-9; }
};

// std::chrono::steady_clock: for timeouts, rates and durations.
class MonotonicClock final : public Clock {
 public:
  int64_t NowNs() const override;
};

// std::chrono::system_clock (ns since the Unix epoch): for stamps that cross processes.
class WallClock final : public Clock {
 public:
  int64_t NowNs() const override;
};

// A clock that moves only when told to. Thread-safe.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(int64_t start_ns = 0) : now_ns_(start_ns) {}
  int64_t NowNs() const override { return now_ns_.load(); }
  void SetNs(int64_t now_ns) { now_ns_.store(now_ns); }
  void AdvanceNs(int64_t dt_ns) { now_ns_.fetch_add(dt_ns); }
  void AdvanceS(double dt_s) { AdvanceNs(static_cast<int64_t>(dt_s * 1e9)); }

 private:
  std::atomic<int64_t> now_ns_;
};

}  // namespace haul
