#include "scenes.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "haul/common/se2.h"

namespace haul::bench {
namespace {

constexpr double kGoalX = 7.0;
constexpr double kRobotRadius = 0.12;
constexpr double kSystemRadius = 0.5;
constexpr double kBarRadius = 0.3;  // corridor-turn's payload disc (footprints)
constexpr double kMargin = 0.25;
constexpr double kWallDisc = 0.2;     // radius of the discs that make walls
constexpr double kWallSpacing = 0.3;  // centre to centre: the discs overlap, no leak

struct Disc {
  double x, y, r;
};

// splitmix64: the same numbers on every platform (std:: distributions are not portable).
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }

 private:
  double Unit() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  uint64_t state_;
};

uint64_t SceneSeed(const SceneSpec& spec) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a over the family name, then robots and seed
  for (char c : spec.family) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h ^ (static_cast<uint64_t>(spec.robots) << 40) ^ spec.seed;
}

std::vector<Vec2> RingFormation(int robots) {
  const double ring = std::max(0.4, 0.3 * robots / (2.0 * kPi));
  std::vector<Vec2> offsets;
  for (int i = 0; i < robots; ++i) {
    const double angle = 2.0 * kPi * (i + 0.5) / robots;
    offsets.push_back({ring * std::cos(angle), ring * std::sin(angle)});
  }
  return offsets;
}

// Two rows 0.3 m apart across the way, the robots of a row spread over the line's width.
double LineWidth(int robots) { return std::max(1.5, ((robots + 1) / 2 - 1) * 0.3); }

std::vector<Vec2> LineFormation(int robots) {
  std::vector<Vec2> offsets;
  const int rows[2] = {(robots + 1) / 2, robots / 2};
  for (int row = 0; row < 2; ++row) {
    for (int i = 0; i < rows[row]; ++i) {
      const double y = rows[row] == 1 ? 0.0 : LineWidth(robots) * (i / (rows[row] - 1.0) - 0.5);
      offsets.push_back({row == 0 ? 0.15 : -0.15, y});
    }
  }
  return offsets;
}

// The team's safety radius: the bubble (sim::BubbleRadius) plus the margin.
double SafetyRadius(const std::vector<Vec2>& offsets) {
  double bubble = kSystemRadius;
  for (const Vec2& o : offsets) bubble = std::max(bubble, std::hypot(o.x_m, o.y_m) + kRobotRadius);
  return bubble + kMargin;
}

// Wall discs from a to b, every kWallSpacing, except where `skip` says.
void AddWall(const Vec2& a, const Vec2& b, const std::function<bool(const Vec2&)>& skip,
             std::vector<Disc>* discs) {
  const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  const int count = static_cast<int>(std::floor(length / kWallSpacing + 1e-9));
  for (int i = 0; i <= count; ++i) {
    const double t = count == 0 ? 0.0 : i / static_cast<double>(count);
    const Vec2 p{a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)};
    if (!skip || !skip(p)) discs->push_back({p.x_m, p.y_m, kWallDisc});
  }
}

std::vector<Disc> WallGap(double safety_radius_m, Random* random) {
  const double x = random->Uniform(2.5, 4.5);
  const double gap_y = random->Uniform(-1.5, 1.5);
  const double gap = 2.0 * safety_radius_m + random->Uniform(0.2, 0.6);  // clear width
  std::vector<Disc> discs;
  AddWall({x, -5.0}, {x, 5.0},
          [&](const Vec2& p) { return std::abs(p.y_m - gap_y) < 0.5 * gap + kWallDisc; }, &discs);
  return discs;
}

std::vector<Disc> UTrap(double safety_radius_m, Random* random) {
  const double bottom_x = random->Uniform(4.5, 5.5);
  const double depth = random->Uniform(1.5, 2.5);
  const double half = random->Uniform(safety_radius_m + 0.2, safety_radius_m + 0.8) + kWallDisc;
  const double y = random->Uniform(-0.4, 0.4);
  std::vector<Disc> discs;
  AddWall({bottom_x, y - half}, {bottom_x, y + half}, nullptr, &discs);
  AddWall({bottom_x - depth, y - half}, {bottom_x - kWallSpacing, y - half}, nullptr, &discs);
  AddWall({bottom_x - depth, y + half}, {bottom_x - kWallSpacing, y + half}, nullptr, &discs);
  return discs;
}

std::vector<Disc> CorridorRoom(int robots, Random* random) {
  // The corridor is narrower than the line's own footprint across (robots and all), and wider
  // than its depth plus both margins: it fits turned by 90 degrees, never across.
  const double across = LineWidth(robots) + 2.0 * kRobotRadius;
  const double along = 0.3 + 2.0 * (kRobotRadius + kMargin);
  const double clear = random->Uniform(along + 0.1, across - 0.2);
  const double mouth_x = random->Uniform(1.5, 2.0);
  const double length = random->Uniform(1.5, 2.5);
  const double y = random->Uniform(-0.2, 0.2);
  const double half_room = 0.5 * LineWidth(robots) + 1.5;
  const double wall_y = 0.5 * clear + kWallDisc;  // corridor walls' centre lines, from y
  std::vector<Disc> discs;
  AddWall({-2.0, -half_room}, {mouth_x, -half_room}, nullptr, &discs);
  AddWall({-2.0, half_room}, {mouth_x, half_room}, nullptr, &discs);
  AddWall({-2.0, -half_room}, {-2.0, half_room}, nullptr, &discs);
  AddWall({mouth_x, -half_room}, {mouth_x, half_room},
          [&](const Vec2& p) { return std::abs(p.y_m - y) < wall_y; }, &discs);
  AddWall({mouth_x, y - wall_y}, {mouth_x + length, y - wall_y}, nullptr, &discs);
  AddWall({mouth_x, y + wall_y}, {mouth_x + length, y + wall_y}, nullptr, &discs);
  return discs;
}

std::vector<Disc> Clutter(double per_m2, double safety_radius_m, Random* random) {
  const int count = static_cast<int>(std::lround(per_m2 * 25.0));
  std::vector<Disc> discs;
  for (int tries = 0; static_cast<int>(discs.size()) < count && tries < 10000; ++tries) {
    const Disc d{random->Uniform(1.0, 6.0), random->Uniform(-2.5, 2.5), random->Uniform(0.1, 0.3)};
    const double keep_out = safety_radius_m + d.r + 0.3;
    if (std::hypot(d.x, d.y) < keep_out || std::hypot(d.x - kGoalX, d.y) < keep_out) continue;
    discs.push_back(d);
  }
  return discs;
}

std::vector<Disc> FamilyDiscs(const SceneSpec& spec, double safety_radius_m, Random* random) {
  if (spec.family == "wall-gap") return WallGap(safety_radius_m, random);
  if (spec.family == "u-trap") return UTrap(safety_radius_m, random);
  if (spec.family == "corridor-turn") return CorridorRoom(spec.robots, random);
  if (spec.family == "clutter-sparse") return Clutter(0.1, safety_radius_m, random);
  if (spec.family == "clutter-medium") return Clutter(0.2, safety_radius_m, random);
  return Clutter(0.3, safety_radius_m, random);  // clutter-dense, checked by the caller
}

void CheckSpec(const SceneSpec& spec) {
  bool known = false;
  std::string names;
  for (const std::string& f : SceneFamilies()) {
    known = known || f == spec.family;
    names += (names.empty() ? "" : ", ") + f;
  }
  if (!known) {
    throw std::invalid_argument("unknown scene family '" + spec.family + "' (known: " + names +
                                ")");
  }
  if (spec.robots < 2 || spec.robots > 64) {
    throw std::invalid_argument("scene robots: expected 2..64, got " +
                                std::to_string(spec.robots));
  }
}

std::string Number(double value) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.4f", value);
  return b;
}

}  // namespace

const std::vector<std::string>& SceneFamilies() {
  static const std::vector<std::string> kFamilies = {
      "wall-gap", "u-trap", "corridor-turn", "clutter-sparse", "clutter-medium", "clutter-dense"};
  return kFamilies;
}

std::string SceneName(const SceneSpec& spec) {
  return spec.family + "/r" + std::to_string(spec.robots) + "/s" + std::to_string(spec.seed);
}

std::string SceneYaml(const SceneSpec& spec) {
  CheckSpec(spec);
  const std::vector<Vec2> formation =
      spec.family == "corridor-turn" ? LineFormation(spec.robots) : RingFormation(spec.robots);
  Random random(SceneSeed(spec));
  const std::vector<Disc> discs = FamilyDiscs(spec, SafetyRadius(formation), &random);
  std::string y = "# haul-bench scenes: " + SceneName(spec) + " (bench/src/scenes.h)\n";
  y += "name: " + SceneName(spec) + "\nstart: [0, 0, 0]\ngoal: [" + Number(kGoalX) +
       ", 0, 0]\nsteps: 20\npreset: paper-table\ntime_step_s: 8\n";
  // The corridor's team carries a bar across its line: its own disc is small, and the robots'
  // discs (footprints) say where the team is.
  const bool corridor = spec.family == "corridor-turn";
  y += "system_radius_m: " + Number(corridor ? kBarRadius : kSystemRadius) +
       "\nrobot_radius_m: " + Number(kRobotRadius) + "\nsafety_margin_m: " + Number(kMargin) +
       "\n" + (corridor ? "footprints: true\n" : "");
  y += "sim: {motor_time_constant_s: 0.1, wheel_speed_noise_radps: 0.05, seed: " +
       std::to_string(spec.seed) + "}\nformation:\n";
  for (const Vec2& o : formation) y += "  - {x_m: " + Number(o.x_m) + ", y_m: " + Number(o.y_m) + "}\n";
  y += discs.empty() ? "obstacles: []\n" : "obstacles:\n";
  for (const Disc& d : discs) {
    y += "  - {x_m: " + Number(d.x) + ", y_m: " + Number(d.y) + ", radius_m: " + Number(d.r) + "}\n";
  }
  return y;
}

sim::Scenario MakeScene(const SceneSpec& spec) {
  return sim::ParseScenario(SceneYaml(spec), SceneName(spec));
}

}  // namespace haul::bench
