#pragma once
// The FrameSource implementations behind MakeSource(). Internal to mocap_bridge.

#include <memory>
#include <string>

#include "haul/mocap_bridge/natnet_session.h"
#include "haul/mocap_bridge/sources.h"

namespace haul::mocap {

std::unique_ptr<FrameSource> MakeNatNetSource(const SourceSpec& spec, const SourceOptions& o);
std::unique_ptr<FrameSource> MakePcapSource(const std::string& file, const SourceOptions& o);
std::unique_ptr<FrameSource> MakeCsvSource(const std::string& file, const SourceOptions& o);

// A NatNet session's frames and its decoder's refusals, by reason.
SourceCounters SessionCounters(const NatNetSession& session);

// Monotonic nanoseconds (std::chrono::steady_clock).
int64_t MonoNowNs();

// Paces a replay: recorded time t (ns, any epoch) is due at start + (t - t0) / speed.
class ReplayPacer {
 public:
  ReplayPacer(double speed, std::function<bool()> stop_requested)
      : speed_(speed), stop_requested_(std::move(stop_requested)) {}
  // Sleeps until `recorded_ns` is due; false when stopped first. Throws std::runtime_error when
  // the recorded time jumps ahead by more than kMaxGapS from the packet before (a corrupted
  // time stamp, which would otherwise be waited for).
  bool WaitFor(int64_t recorded_ns);
  static constexpr double kMaxGapS = 3600.0;

 private:
  double speed_;
  std::function<bool()> stop_requested_;
  bool started_ = false;
  int64_t first_recorded_ns_ = 0;
  int64_t start_mono_ns_ = 0;
  int64_t last_recorded_ns_ = 0;
};

}  // namespace haul::mocap
