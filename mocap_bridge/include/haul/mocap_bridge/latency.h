#pragma once
// Latency samples and their percentiles, for the bridge's end-of-run report and the benchmark.

#include <cstdint>
#include <string>
#include <vector>

namespace haul::mocap {

class LatencySamples {
 public:
  explicit LatencySamples(size_t max_samples = 1 << 20) : max_(max_samples) {
    samples_.reserve(max_ < 4096 ? max_ : 4096);
  }
  // Keeps the first `max_samples`; later ones are counted only.
  void Add(int64_t ns) {
    ++count_;
    if (samples_.size() < max_) samples_.push_back(ns);
  }
  uint64_t count() const { return count_; }
  // p in [0, 1]; 0 when there are no samples.
  int64_t PercentileNs(double p) const;
  // "median 41.2 us, p99 88.0 us, max 120.3 us over 1200 frames".
  std::string Summary() const;

 private:
  size_t max_;
  uint64_t count_ = 0;
  std::vector<int64_t> samples_;
};

}  // namespace haul::mocap
