#pragma once
// A collision-free reference path for the planner (internal header).
//
// The paper's reference is the straight start-goal line. When obstacles block it, the local
// solver can only weave between them, and where two safety discs overlap no weave is
// collision-free (Experiment 1: (1, 0.4) and (2, -0.4) are 1.28 m apart with R = 0.75 m). A
// grid A* search around the inflated discs, shortened by line-of-sight, picks the way around.

#include <vector>

#include "haul/common/se2.h"

namespace haul::planner::internal {

struct Disc {
  Vec2 center;
  double radius_m = 0.0;  // already inflated by the caller
};

struct DetourOptions {
  double cell_m = 0.1;
  double border_m = 1.0;  // search area: bounding box of start, goal and discs, plus this
};

// A polyline from `start` to `goal` that keeps every segment outside every disc. Returns just
// {start, goal} when the straight line is clear, and also when no path exists or an end point
// lies inside a disc (the factors then do what they can).
std::vector<Vec2> DetourPolyline(const Vec2& start, const Vec2& goal,
                                 const std::vector<Disc>& discs, const DetourOptions& options);

// `count` + 1 points evenly spaced by arc length along `polyline` (first and last included).
std::vector<Vec2> ResampleByArcLength(const std::vector<Vec2>& polyline, int count);

}  // namespace haul::planner::internal
