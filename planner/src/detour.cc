#include "detour.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "haul/planner/problem.h"

namespace haul::planner::internal {
namespace {

bool SegmentClear(const Vec2& a, const Vec2& b, const std::vector<Disc>& discs) {
  for (const Disc& d : discs) {
    if (SegmentDistance(a, b, d.center) < d.radius_m) return false;
  }
  return true;
}

struct Grid {
  double x0 = 0.0, y0 = 0.0, cell = 0.05;
  int nx = 0, ny = 0;
  std::vector<char> blocked;
  int Index(int ix, int iy) const { return iy * nx + ix; }
  Vec2 Center(int index) const {
    return {x0 + (index % nx + 0.5) * cell, y0 + (index / nx + 0.5) * cell};
  }
  int CellOf(const Vec2& p) const {
    const int ix = std::clamp(static_cast<int>((p.x_m - x0) / cell), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>((p.y_m - y0) / cell), 0, ny - 1);
    return Index(ix, iy);
  }
};

Grid MakeGrid(const Vec2& start, const Vec2& goal, const std::vector<Disc>& discs,
              const DetourOptions& options) {
  double lo_x = std::min(start.x_m, goal.x_m), hi_x = std::max(start.x_m, goal.x_m);
  double lo_y = std::min(start.y_m, goal.y_m), hi_y = std::max(start.y_m, goal.y_m);
  for (const Disc& d : discs) {
    lo_x = std::min(lo_x, d.center.x_m - d.radius_m);
    hi_x = std::max(hi_x, d.center.x_m + d.radius_m);
    lo_y = std::min(lo_y, d.center.y_m - d.radius_m);
    hi_y = std::max(hi_y, d.center.y_m + d.radius_m);
  }
  // The start sits well inside a cell, never on a cell boundary, so rounding noise cannot move
  // it to a neighbouring cell. The odd in-cell offsets keep round-numbered obstacles and radii
  // off exact ties with cell centres. Both keep the search the same when the whole scenario is
  // rotated (see Quantise).
  Grid g;
  g.cell = options.cell_m;
  const int below_x = static_cast<int>(std::ceil((start.x_m - lo_x + options.border_m) / g.cell));
  const int below_y = static_cast<int>(std::ceil((start.y_m - lo_y + options.border_m) / g.cell));
  g.x0 = start.x_m - (below_x + 0.5 + 0.1234567) * g.cell;
  g.y0 = start.y_m - (below_y + 0.5 + 0.2345671) * g.cell;
  g.nx = below_x + static_cast<int>(std::ceil((hi_x + options.border_m - start.x_m) / g.cell)) + 2;
  g.ny = below_y + static_cast<int>(std::ceil((hi_y + options.border_m - start.y_m) / g.cell)) + 2;
  g.blocked.assign(static_cast<size_t>(g.nx) * g.ny, 0);
  // Only the cells inside each disc's bounding box are tested, with squared distances.
  for (const Disc& d : discs) {
    const int x_lo = std::max(0, static_cast<int>((d.center.x_m - d.radius_m - g.x0) / g.cell));
    const int x_hi =
        std::min(g.nx - 1, static_cast<int>((d.center.x_m + d.radius_m - g.x0) / g.cell));
    const int y_lo = std::max(0, static_cast<int>((d.center.y_m - d.radius_m - g.y0) / g.cell));
    const int y_hi =
        std::min(g.ny - 1, static_cast<int>((d.center.y_m + d.radius_m - g.y0) / g.cell));
    for (int iy = y_lo; iy <= y_hi; ++iy) {
      for (int ix = x_lo; ix <= x_hi; ++ix) {
        const Vec2 c = g.Center(g.Index(ix, iy));
        const double dx = c.x_m - d.center.x_m, dy = c.y_m - d.center.y_m;
        if (dx * dx + dy * dy < d.radius_m * d.radius_m) g.blocked[g.Index(ix, iy)] = 1;
      }
    }
  }
  return g;
}

// Priorities are quantised to 1 nm so that ties (many grid paths have equal length) break by
// cell index alone, not by rounding noise: the search then picks the same path when the whole
// scenario is rotated, which keeps the planner's solution rotation invariant.
double Quantise(double priority) { return std::round(priority * 1e9); }

// 8-connected A*; returns cell indices from start to goal, or empty.
std::vector<int> AStar(const Grid& g, int start, int goal) {
  const int n = g.nx * g.ny;
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const Vec2 goal_c = g.Center(goal);
  cost[start] = 0.0;
  open.push({Quantise(Distance(g.Center(start), goal_c)), start});
  while (!open.empty()) {
    const auto [f, cur] = open.top();
    open.pop();
    if (cur == goal) break;
    if (f > Quantise(cost[cur] + Distance(g.Center(cur), goal_c))) continue;  // stale entry
    const int cx = cur % g.nx, cy = cur / g.nx;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= g.nx || y >= g.ny) continue;
        const int next = g.Index(x, y);
        if (g.blocked[next]) continue;
        const double c = cost[cur] + g.cell * std::hypot(dx, dy);
        if (c >= cost[next]) continue;
        cost[next] = c;
        parent[next] = cur;
        open.push({Quantise(c + Distance(g.Center(next), goal_c)), next});
      }
    }
  }
  std::vector<int> cells;
  if (parent[goal] < 0 && goal != start) return cells;
  for (int c = goal; c >= 0; c = parent[c]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  return cells;
}

// Greedy line-of-sight shortening of a clear polyline.
std::vector<Vec2> Shorten(const std::vector<Vec2>& points, const std::vector<Disc>& discs) {
  std::vector<Vec2> out{points.front()};
  size_t i = 0;
  while (i + 1 < points.size()) {
    size_t j = points.size() - 1;
    while (j > i + 1 && !SegmentClear(points[i], points[j], discs)) --j;
    out.push_back(points[j]);
    i = j;
  }
  return out;
}

}  // namespace

std::vector<Vec2> DetourPolyline(const Vec2& start, const Vec2& goal,
                                 const std::vector<Disc>& discs, const DetourOptions& options) {
  const std::vector<Vec2> straight{start, goal};
  if (SegmentClear(start, goal, discs)) return straight;
  for (const Disc& d : discs) {
    if (Distance(start, d.center) < d.radius_m || Distance(goal, d.center) < d.radius_m) {
      return straight;
    }
  }
  const Grid grid = MakeGrid(start, goal, discs, options);
  const std::vector<int> cells = AStar(grid, grid.CellOf(start), grid.CellOf(goal));
  if (cells.empty()) return straight;
  std::vector<Vec2> points{start};
  for (size_t k = 1; k + 1 < cells.size(); ++k) points.push_back(grid.Center(cells[k]));
  points.push_back(goal);
  return Shorten(points, discs);
}

std::vector<Vec2> ResampleByArcLength(const std::vector<Vec2>& polyline, int count) {
  if (polyline.size() < 2) return std::vector<Vec2>(count + 1, polyline.front());
  std::vector<double> s{0.0};
  for (size_t k = 1; k < polyline.size(); ++k) {
    s.push_back(s.back() + Distance(polyline[k - 1], polyline[k]));
  }
  std::vector<Vec2> out;
  size_t seg = 0;
  for (int n = 0; n <= count; ++n) {
    const double target = s.back() * n / count;
    while (seg + 2 < polyline.size() && s[seg + 1] < target) ++seg;
    const double length = s[seg + 1] - s[seg];
    const double u = length > 0.0 ? std::clamp((target - s[seg]) / length, 0.0, 1.0) : 0.0;
    const Vec2& a = polyline[seg];
    const Vec2& b = polyline[std::min(seg + 1, polyline.size() - 1)];
    out.push_back({a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m)});
  }
  return out;
}

}  // namespace haul::planner::internal
