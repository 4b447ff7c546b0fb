#include "map_svg.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace haul::bench {
namespace {

std::string Num(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << v;
  return out.str();
}

struct View {
  double x0 = 0, y0 = 0, scale = 1;  // world (x0, y0) at pixel (left, bottom)
  double left = 50, bottom = 0;
  double X(double x) const { return left + (x - x0) * scale; }
  double Y(double y) const { return bottom - (y - y0) * scale; }
};

View Fit(const MapSpec& spec) {
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  auto grow = [&](const Vec2& p, double r) {
    lo_x = std::min(lo_x, p.x_m - r), hi_x = std::max(hi_x, p.x_m + r);
    lo_y = std::min(lo_y, p.y_m - r), hi_y = std::max(hi_y, p.y_m + r);
  };
  for (const MapPath& p : spec.paths) {
    for (const Vec2& q : p.points) grow(q, 0.0);
  }
  for (const MapCircle& c : spec.circles) grow(c.center, c.radius_m);
  for (const MapMarker& m : spec.markers) grow(m.at, 0.0);
  if (!std::isfinite(lo_x))
    throw std::invalid_argument("map '" + spec.title + "': nothing to draw");
  const double pad = 0.3;
  lo_x -= pad, lo_y -= pad, hi_x += pad, hi_y += pad;
  View v;
  v.left = 50;
  v.bottom = spec.height_px - 40.0;
  const double w = spec.width_px - 70.0, h = spec.height_px - 80.0;
  v.scale = std::min(w / std::max(hi_x - lo_x, 1e-6), h / std::max(hi_y - lo_y, 1e-6));
  v.x0 = lo_x;
  v.y0 = lo_y;
  return v;
}

void Grid(const MapSpec& spec, const View& v, std::ostringstream* svg) {
  const double x_hi = v.x0 + (spec.width_px - 70.0) / v.scale;
  const double y_hi = v.y0 + (spec.height_px - 80.0) / v.scale;
  const double step = (x_hi - v.x0) > 12 ? 2.0 : ((x_hi - v.x0) > 4 ? 1.0 : 0.5);
  for (double x = std::ceil(v.x0 / step) * step; x <= x_hi; x += step) {
    *svg << "<line x1=\"" << Num(v.X(x)) << "\" y1=\"" << Num(v.Y(v.y0)) << "\" x2=\""
         << Num(v.X(x)) << "\" y2=\"" << Num(v.Y(y_hi)) << "\" stroke=\"#eeeeee\"/>"
         << "<text x=\"" << Num(v.X(x)) << "\" y=\"" << Num(v.Y(v.y0) + 14)
         << "\" text-anchor=\"middle\" fill=\"#666\">" << (std::abs(x) < 1e-9 ? 0.0 : x)
         << "</text>\n";
  }
  for (double y = std::ceil(v.y0 / step) * step; y <= y_hi; y += step) {
    *svg << "<line x1=\"" << Num(v.X(v.x0)) << "\" y1=\"" << Num(v.Y(y)) << "\" x2=\""
         << Num(v.X(x_hi)) << "\" y2=\"" << Num(v.Y(y)) << "\" stroke=\"#eeeeee\"/>"
         << "<text x=\"" << Num(v.X(v.x0) - 4) << "\" y=\"" << Num(v.Y(y) + 4)
         << "\" text-anchor=\"end\" fill=\"#666\">" << (std::abs(y) < 1e-9 ? 0.0 : y)
         << "</text>\n";
  }
}

}  // namespace

std::string RenderMapSvg(const MapSpec& spec) {
  const View v = Fit(spec);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << spec.width_px << "\" height=\""
      << spec.height_px << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << spec.width_px / 2 << "\" y=\"20\" text-anchor=\"middle\" "
      << "font-size=\"14\">" << spec.title << " (m)</text>\n";
  Grid(spec, v, &svg);
  for (const MapCircle& c : spec.circles) {
    svg << "<circle cx=\"" << Num(v.X(c.center.x_m)) << "\" cy=\"" << Num(v.Y(c.center.y_m))
        << "\" r=\"" << Num(std::max(2.0, c.radius_m * v.scale)) << "\" fill=\"" << c.fill
        << "\" stroke=\"" << c.stroke << "\"" << (c.dashed ? " stroke-dasharray=\"4,3\"" : "")
        << "/>\n";
  }
  int legend = 0;
  for (const MapPath& p : spec.paths) {
    svg << "<polyline fill=\"none\" stroke=\"" << p.color << "\" stroke-width=\"" << p.width_px
        << "\" points=\"";
    for (const Vec2& q : p.points) svg << Num(v.X(q.x_m)) << "," << Num(v.Y(q.y_m)) << " ";
    svg << "\"/>\n";
    if (!p.in_legend) continue;
    const double y = 36 + 14.0 * legend++;
    svg << "<line x1=\"" << spec.width_px - 170 << "\" y1=\"" << y << "\" x2=\""
        << spec.width_px - 150 << "\" y2=\"" << y << "\" stroke=\"" << p.color
        << "\" stroke-width=\"2\"/><text x=\"" << spec.width_px - 145 << "\" y=\"" << y + 4 << "\">"
        << p.name << "</text>\n";
  }
  for (const MapMarker& m : spec.markers) {
    svg << "<circle cx=\"" << Num(v.X(m.at.x_m)) << "\" cy=\"" << Num(v.Y(m.at.y_m))
        << "\" r=\"5\" fill=\"" << m.color << "\"/><text x=\"" << Num(v.X(m.at.x_m) + 7)
        << "\" y=\"" << Num(v.Y(m.at.y_m) - 7) << "\">" << m.label << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace haul::bench
