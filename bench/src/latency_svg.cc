// haul-launch's latency picture (latency_svg.h).
#include "latency_svg.h"

#include <algorithm>
#include <cstdio>

#include "haul/sim/metrics.h"

namespace haul::bench::internal {
namespace {

constexpr const char* kHopColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                      "#9467bd", "#8c564b", "#e377c2", "#444444"};
constexpr double kLeft = 130, kBarWidth = 560, kRowHeight = 26, kTop = 96;

std::string Rect(double x, double y, double w, double h, const char* fill, double opacity) {
  char b[200];
  std::snprintf(b, sizeof(b),
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\" "
                "fill-opacity=\"%.2f\"/>\n",
                x, y, std::max(w, 0.0), h, fill, opacity);
  return b;
}

std::string Text(double x, double y, const std::string& s, const char* anchor = "start") {
  char b[120];
  std::snprintf(b, sizeof(b), "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\">", x, y, anchor);
  return b + s + "</text>\n";
}

std::string Figures(const sim::TimeStats& t) {
  char b[96];
  std::snprintf(b, sizeof(b), "%.3f / %.3f / %.3f", t.median_ms, t.p90_ms, t.p99_ms);
  return b;
}

// The stacked bar of the medians, on the rows' scale (the total's p99 fills a row).
std::string StackedMedians(const LatencyBreakdown& b, double scale) {
  std::string s = Text(kLeft, 44, "median of each hop, stacked (ms):");
  double x = kLeft;
  for (size_t h = 0; h + 1 < kLatencyHops.size(); ++h) {
    const double w = sim::Summarize(b.hops_ms[h]).median_ms * scale;
    s += Rect(x, 52, w, 22, kHopColors[h], 0.9);
    x += w;
  }
  return s;
}

std::string HopRow(size_t h, const std::vector<double>& ms, double scale) {
  const sim::TimeStats t = sim::Summarize(ms);
  const double y = kTop + static_cast<double>(h) * kRowHeight;
  std::string s = Text(kLeft - 8, y + 15, kLatencyHops[h], "end");
  s += Rect(kLeft, y + 3, std::min(t.p90_ms * scale, kBarWidth), 16, kHopColors[h], 0.35);
  s += Rect(kLeft, y + 3, std::min(t.median_ms * scale, kBarWidth), 16, kHopColors[h], 0.9);
  s += Rect(kLeft + std::min(t.p99_ms * scale, kBarWidth) - 1, y, 2, 22, "#000000", 1.0);
  return s + Text(kLeft + kBarWidth + 10, y + 15, Figures(t));
}

}  // namespace

std::string LatencySvg(const std::string& title, const LatencyBreakdown& b) {
  const double height = kTop + kRowHeight * static_cast<double>(kLatencyHops.size()) + 40;
  char head[400];
  std::snprintf(head, sizeof(head),
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"%.0f\" "
                "font-family=\"sans-serif\" font-size=\"12\">\n"
                "<rect width=\"100%%\" height=\"100%%\" fill=\"#ffffff\"/>\n",
                height);
  std::string s = head + Text(10, 20, title);
  const std::vector<double>& total = b.hops_ms.back();
  if (total.empty()) return s + Text(10, 60, "no command with every latency stamp") + "</svg>\n";
  // Scale: the total's p99 fills the bar (a longer p99 of one hop is cut at the bar's end).
  const double scale = kBarWidth / std::max(sim::Summarize(total).p99_ms, 1e-6);
  s += StackedMedians(b, scale);
  for (size_t h = 0; h < kLatencyHops.size(); ++h) s += HopRow(h, b.hops_ms[h], scale);
  char foot[200];
  std::snprintf(foot, sizeof(foot),
                "ms median / p90 / p99 over %zu commands; dark bar median, light bar p90, "
                "tick p99",
                total.size());
  s += Text(10, height - 14, foot);
  return s + "</svg>\n";
}

}  // namespace haul::bench::internal
