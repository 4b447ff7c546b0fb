#pragma once
// A top view of a run as SVG: paths, circles (obstacles and their safety discs) and markers,
// drawn to scale with equal axes, a grid in metres and a legend.

#include <string>
#include <vector>

#include "haul/common/se2.h"

namespace haul::bench {

struct MapPath {
  std::string name;
  std::vector<Vec2> points;
  std::string color;  // any SVG colour
  double width_px = 1.5;
  bool in_legend = true;
};

struct MapCircle {
  Vec2 center;
  double radius_m = 0.0;
  std::string fill;  // "none" for an outline only
  std::string stroke;
  bool dashed = false;
};

struct MapMarker {
  std::string label;
  Vec2 at;
  std::string color;
};

struct MapSpec {
  std::string title;
  int width_px = 800;
  int height_px = 600;
  std::vector<MapPath> paths;
  std::vector<MapCircle> circles;
  std::vector<MapMarker> markers;
};

// Throws std::invalid_argument when there is nothing to draw.
std::string RenderMapSvg(const MapSpec& spec);

}  // namespace haul::bench
