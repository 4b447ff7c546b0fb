#pragma once
// haul-launch's latency picture (DIR/latency.svg): where the time from a mocap packet to the CAN
// frame goes, hop by hop. Internal to haul_launch.

#include <string>

#include "launch_truth.h"

namespace haul::bench::internal {

// One stacked bar of the hops' medians (what a typical command spends where), then a row per
// hop and the total: a bar to the median, a lighter one to p90, a tick at p99, the figures
// beside it. An empty breakdown gives a picture that says so.
std::string LatencySvg(const std::string& title, const LatencyBreakdown& breakdown);

}  // namespace haul::bench::internal
