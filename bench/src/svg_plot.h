#pragma once
// Line plots written as SVG by our own code (no plotting dependency): a framed axis with
// ticks, axis labels, a title, a legend, and an optional log10 y axis.

#include <string>
#include <vector>

namespace haul::bench {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite points are skipped
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;  // log10 axis (all x must be > 0)
  bool log_y = false;  // log10 axis (all y must be > 0)
  int width_px = 640;
  int height_px = 420;
  std::vector<PlotSeries> series;
};

// The SVG document. Throws std::invalid_argument for an empty plot, mismatched x/y lengths,
// or a non-positive value on a log axis (naming the series and the point).
std::string RenderSvg(const PlotSpec& spec);

// Writes RenderSvg(spec) to `path`; throws std::runtime_error naming the file on failure.
void WriteSvg(const std::string& path, const PlotSpec& spec);

}  // namespace haul::bench
