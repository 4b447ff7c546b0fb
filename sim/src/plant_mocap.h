#pragma once
// The simulated mocap system: frames captured at a fixed rate from the true poses, with noise,
// latency and dropouts, in Motive's frame. Internal to haul_plant.

#include <cstdint>
#include <deque>
#include <random>
#include <utility>
#include <vector>

#include "haul/natnet/natnet.h"
#include "haul/sim/plant_scenario.h"

namespace haul::sim {

class MocapStream {
 public:
  // `bodies`: how many rigid bodies a frame holds (the payload first, then the robots).
  MocapStream(const PlantMocapOptions& options, size_t bodies, uint64_t seed);

  // Captures every frame due up to `t_ns` from `poses_W` (payload first); a frame whose capture
  // time falls in one of the `dropouts` ([start_ns, end_ns)) is lost.
  void Capture(int64_t t_ns, const std::vector<Pose2>& poses_W,
               const std::vector<std::pair<int64_t, int64_t>>& dropouts);
  // Moves the frames whose send time has come to `out`.
  void PopDue(int64_t t_ns, std::vector<mocap::FrameOfData>* out);

  uint64_t captured() const { return captured_; }
  uint64_t dropped() const { return dropped_; }

 private:
  int64_t CaptureNs(int64_t k) const;
  mocap::FrameOfData Frame(int64_t capture_ns, const std::vector<Pose2>& poses_W);

  PlantMocapOptions options_;
  size_t bodies_;
  int64_t latency_ns_;
  int32_t frame_number_ = 0;  // frames captured (or lost) so far; frame k is numbered k + 1
  uint64_t captured_ = 0;
  uint64_t dropped_ = 0;
  std::deque<mocap::FrameOfData> queue_;  // by send time (transmit_ticks)
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace haul::sim
