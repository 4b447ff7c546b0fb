#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace haul::bench {
namespace {

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                   "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Num(double v) {
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

// One axis: data range, mapped linearly (or in log10) onto [pixel_lo, pixel_hi].
struct Axis {
  bool log = false;
  double lo = 0.0, hi = 1.0;  // in axis units (log10 of data when log)
  double pixel_lo = 0.0, pixel_hi = 1.0;

  double Map(double v) const {
    const double a = log ? std::log10(v) : v;
    return pixel_lo + (a - lo) / (hi - lo) * (pixel_hi - pixel_lo);
  }
  // Tick values in data units.
  std::vector<double> Ticks() const {
    std::vector<double> ticks;
    if (log) {
      for (int e = static_cast<int>(std::floor(lo)); e <= static_cast<int>(std::ceil(hi)); ++e) {
        if (e >= lo - 1e-9 && e <= hi + 1e-9) ticks.push_back(std::pow(10.0, e));
      }
      if (ticks.size() < 2) ticks = {std::pow(10.0, lo), std::pow(10.0, hi)};
      return ticks;
    }
    const double raw = (hi - lo) / 5.0;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
      if (raw <= m * mag) {
        step = m * mag;
        break;
      }
    }
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
      ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
    }
    return ticks;
  }
};

Axis MakeAxis(const std::vector<double>& values, bool log, double pixel_lo, double pixel_hi) {
  Axis a;
  a.log = log;
  a.pixel_lo = pixel_lo;
  a.pixel_hi = pixel_hi;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    const double u = log ? std::log10(v) : v;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  if (log) {
    lo = std::floor(lo * 2.0) / 2.0;  // half-decade margins
    hi = std::ceil(hi * 2.0) / 2.0;
  } else {
    if (lo > 0.0 && lo < 0.5 * hi) lo = 0.0;  // start at zero when that costs little
    const double pad = 0.05 * (hi - lo);
    hi += pad;
    if (lo != 0.0) lo -= pad;
  }
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  a.lo = lo;
  a.hi = hi;
  return a;
}

void Check(const PlotSpec& spec, std::vector<double>* xs, std::vector<double>* ys) {
  if (spec.series.empty()) throw std::invalid_argument("plot '" + spec.title + "': no series");
  for (const PlotSeries& s : spec.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("plot '" + spec.title + "': series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x and " +
                                  std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if ((spec.log_x && s.x[i] <= 0.0) || (spec.log_y && s.y[i] <= 0.0)) {
        throw std::invalid_argument("plot '" + spec.title + "': series '" + s.name + "' point " +
                                    std::to_string(i) + " is not positive on a log axis");
      }
      xs->push_back(s.x[i]);
      ys->push_back(s.y[i]);
    }
  }
  if (xs->empty()) throw std::invalid_argument("plot '" + spec.title + "': no finite points");
}

// The plot area in pixels.
struct Frame {
  double left, right, top, bottom;
};

// Grid lines and tick labels of both axes.
void DrawGrid(const Axis& ax, const Axis& ay, const Frame& f, std::ostringstream* svg) {
  for (double t : ax.Ticks()) {
    const double px = ax.Map(t);
    *svg << "<line x1=\"" << Num(px) << "\" y1=\"" << f.top << "\" x2=\"" << Num(px) << "\" y2=\""
         << f.bottom << "\" stroke=\"#e5e5e5\"/>\n<text x=\"" << Num(px) << "\" y=\""
         << f.bottom + 16 << "\" text-anchor=\"middle\">" << Num(t) << "</text>\n";
  }
  for (double t : ay.Ticks()) {
    const double py = ay.Map(t);
    *svg << "<line x1=\"" << f.left << "\" y1=\"" << Num(py) << "\" x2=\"" << f.right << "\" y2=\""
         << Num(py) << "\" stroke=\"#e5e5e5\"/>\n<text x=\"" << f.left - 6 << "\" y=\""
         << Num(py + 4) << "\" text-anchor=\"end\">" << Num(t) << "</text>\n";
  }
}

// The frame around the plot area and the axis labels.
void DrawFrame(const PlotSpec& spec, const Frame& f, std::ostringstream* svg) {
  *svg << "<rect x=\"" << f.left << "\" y=\"" << f.top << "\" width=\"" << f.right - f.left
       << "\" height=\"" << f.bottom - f.top << "\" fill=\"none\" stroke=\"black\"/>\n"
       << "<text x=\"" << (f.left + f.right) / 2 << "\" y=\"" << spec.height_px - 18
       << "\" text-anchor=\"middle\">" << Escape(spec.x_label) << "</text>\n"
       << "<text transform=\"translate(18," << (f.top + f.bottom) / 2
       << ") rotate(-90)\" text-anchor=\"middle\">" << Escape(spec.y_label) << "</text>\n";
}

// Series `k`: its line, its points (finite ones only) and its legend entry.
void DrawSeries(const PlotSeries& s, size_t k, const Axis& ax, const Axis& ay, const Frame& f,
                std::ostringstream* svg) {
  const char* color = kColors[k % (sizeof(kColors) / sizeof(kColors[0]))];
  *svg << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"2\" points=\"";
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
      *svg << Num(ax.Map(s.x[i])) << "," << Num(ay.Map(s.y[i])) << " ";
    }
  }
  *svg << "\"/>\n";
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    *svg << "<circle cx=\"" << Num(ax.Map(s.x[i])) << "\" cy=\"" << Num(ay.Map(s.y[i]))
         << "\" r=\"3\" fill=\"" << color << "\"/>\n";
  }
  const double ly = f.top + 14 + 16.0 * static_cast<double>(k);
  *svg << "<line x1=\"" << f.left + 10 << "\" y1=\"" << Num(ly) << "\" x2=\"" << f.left + 30
       << "\" y2=\"" << Num(ly) << "\" stroke=\"" << color << "\" stroke-width=\"2\"/>\n"
       << "<text x=\"" << f.left + 36 << "\" y=\"" << Num(ly + 4) << "\">" << Escape(s.name)
       << "</text>\n";
}

}  // namespace

std::string RenderSvg(const PlotSpec& spec) {
  std::vector<double> xs, ys;
  Check(spec, &xs, &ys);
  const Frame f{78, spec.width_px - 20.0, 40, spec.height_px - 58.0};
  const Axis ax = MakeAxis(xs, spec.log_x, f.left, f.right);
  const Axis ay = MakeAxis(ys, spec.log_y, f.bottom, f.top);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << spec.width_px << "\" height=\""
      << spec.height_px << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << spec.width_px / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
      << Escape(spec.title) << "</text>\n";
  DrawGrid(ax, ay, f, &svg);
  DrawFrame(spec, f, &svg);
  for (size_t k = 0; k < spec.series.size(); ++k) DrawSeries(spec.series[k], k, ax, ay, f, &svg);
  svg << "</svg>\n";
  return svg.str();
}

void WriteSvg(const std::string& path, const PlotSpec& spec) {
  const std::string text = RenderSvg(spec);
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << text;
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace haul::bench
