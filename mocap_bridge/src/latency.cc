#include "haul/mocap_bridge/latency.h"

#include <cstdio>

#include "haul/common/stats.h"

namespace haul::mocap {

int64_t LatencySamples::PercentileNs(double p) const {
  if (samples_.empty()) return 0;
  // Exact as doubles: a latency would have to exceed 2^53 ns (104 days) to lose a nanosecond.
  return static_cast<int64_t>(
      haul::Quantile(std::vector<double>(samples_.begin(), samples_.end()), p));
}

std::string LatencySamples::Summary() const {
  char text[160];
  std::snprintf(text, sizeof(text), "median %.1f us, p99 %.1f us, max %.1f us over %llu frames",
                PercentileNs(0.5) * 1e-3, PercentileNs(0.99) * 1e-3, PercentileNs(1.0) * 1e-3,
                static_cast<unsigned long long>(count_));
  return text;
}

}  // namespace haul::mocap
