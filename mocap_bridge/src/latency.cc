#include "haul/mocap_bridge/latency.h"

#include <algorithm>
#include <cstdio>

namespace haul::mocap {

int64_t LatencySamples::PercentileNs(double p) const {
  if (samples_.empty()) return 0;
  std::vector<int64_t> sorted = samples_;
  const size_t at = std::min(sorted.size() - 1, static_cast<size_t>(p * (sorted.size() - 1) + 0.5));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(at), sorted.end());
  return sorted[at];
}

std::string LatencySamples::Summary() const {
  char text[160];
  std::snprintf(text, sizeof(text), "median %.1f us, p99 %.1f us, max %.1f us over %llu frames",
                PercentileNs(0.5) * 1e-3, PercentileNs(0.99) * 1e-3, PercentileNs(1.0) * 1e-3,
                static_cast<unsigned long long>(count_));
  return text;
}

}  // namespace haul::mocap
