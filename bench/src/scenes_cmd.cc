#include "scenes_cmd.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "compare.h"
#include "flags.h"
#include "haul/common/json_writer.h"
#include "haul/planner/methods.h"
#include "haul/sim/metrics.h"
#include "haul/sim/mission.h"
#include "map_svg.h"
#include "scenes.h"

namespace haul::bench {
namespace {

struct ScenesOptions {
  std::vector<std::string> families = SceneFamilies();
  std::vector<int> robots = {4, 8, 16};
  int seeds = 20;
  int first_seed = 1000;
  std::vector<std::string> methods = planner::PlannerMethods();
  std::vector<std::string> references = {"detour", "straight"};
  std::string json;
  std::string svg_dir;
  std::string write_dir;
  bool quiet = false;
};

Flags ScenesFlags(ScenesOptions* o) {
  Flags flags("haul-bench",
              "scenes [--families LIST] [--robots LIST] [--seeds N] [--first-seed S]\n"
              "           [--methods LIST] [--references LIST] [--json OUT] [--svg-dir DIR]\n"
              "           [--write-scenes DIR] [--quiet]");
  flags.Custom("--families", "LIST", NameList(&o->families),
               "scene families (default all: wall-gap, u-trap, corridor-turn,\n"
               "clutter-sparse, clutter-medium, clutter-dense; bench/src/scenes.h)")
      .Custom("--robots", "LIST", CountList(&o->robots), "team sizes, 2..64 (default 4,8,16)")
      .Integer("--seeds", "N", &o->seeds, kCount, "scenes per family and team size (default 20)")
      .Integer("--first-seed", "S", &o->first_seed, kCount,
               "seeds S..S+N-1 (default 1000; no method was tuned on any seed)")
      .Custom("--methods", "LIST", NameList(&o->methods), "default all: fg,mpc-c-g,mpc-c-gf,"
              "mpc-p-g,mpc-p-gf")
      .Custom("--references", "LIST", NameList(&o->references),
              "the priors' reference: detour (around the obstacles, ours), straight\n"
              "(the paper's); default detour,straight")
      .Text("--json", "OUT", &o->json, "one object per family, team size, reference and method")
      .Text("--svg-dir", "DIR", &o->svg_dir,
            "a map per family and reference of its first scene: scenes_FAMILY_REF.svg")
      .Text("--write-scenes", "DIR", &o->write_dir,
            "also write every scene's YAML there (FAMILY_rN_sSEED.yaml), for haul-bench run")
      .Switch("--quiet", &o->quiet, "no progress on stderr");
  return flags;
}

void CheckOptions(const ScenesOptions& o) {
  for (const std::string& f : o.families) {
    try {
      SceneYaml({f, 4, 1});
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--families: ") + e.what());
    }
  }
  for (int r : o.robots) {
    if (r < 2 || r > 64) throw UsageError("--robots: expected 2..64, got " + std::to_string(r));
  }
  CheckMethods(o.methods);
  for (const std::string& r : o.references) {
    if (r != "detour" && r != "straight") {
      throw UsageError("--references: unknown reference '" + r + "' (known: detour, straight)");
    }
  }
}

// One family, team size, reference and method over the seeds.
struct Cell {
  std::string family, reference, method;
  int robots = 0;
  std::vector<sim::Metrics> runs;
  sim::MissionResult first;  // the first seed's mission, for the map
};

bool Success(const sim::Metrics& m) { return m.reached_goal && m.collision_free; }

struct CellFigures {
  int successes = 0, collisions = 0, stuck = 0;
  double goal_median_m = 0.0, clearance_min_m = 0.0, inter_robot_max_m = 0.0;
  double mission_median_ms = 0.0, mission_p90_ms = 0.0, solve_median_ms = 0.0;
  double length_median_m = 0.0;  // over the successful runs; 0 without one
};

CellFigures Figures(const Cell& cell) {
  CellFigures f;
  f.clearance_min_m = std::numeric_limits<double>::infinity();
  std::vector<double> goal, mission, solve, length;
  for (const sim::Metrics& m : cell.runs) {
    f.successes += Success(m) ? 1 : 0;
    f.collisions += m.collision_free ? 0 : 1;
    f.stuck += m.reached_goal ? 0 : 1;
    f.clearance_min_m = std::min(f.clearance_min_m, m.min_clearance_m);
    f.inter_robot_max_m = std::max(f.inter_robot_max_m, m.max_inter_robot_error_m);
    goal.push_back(m.distance_to_goal_m);
    mission.push_back(m.solve_time.total_ms);
    solve.push_back(m.solve_time.median_ms);
    if (Success(m)) length.push_back(m.path_length_m);
  }
  f.goal_median_m = sim::Summarize(goal).median_ms;  // Summarize is unit-agnostic
  const sim::TimeStats t = sim::Summarize(mission);
  f.mission_median_ms = t.median_ms;
  f.mission_p90_ms = t.p90_ms;
  f.solve_median_ms = sim::Summarize(solve).median_ms;
  f.length_median_m = length.empty() ? 0.0 : sim::Summarize(length).median_ms;
  return f;
}

sim::Scenario WithReference(sim::Scenario scene, const std::string& reference) {
  scene.planner.problem.route_around_obstacles = reference == "detour";
  scene.name += "/" + reference;
  return scene;
}

// Runs every method on `scene` for every reference, interleaved, into cells[ref][method].
void RunScene(const sim::Scenario& scene, const ScenesOptions& o,
              std::vector<std::vector<Cell>>* cells) {
  for (size_t r = 0; r < o.references.size(); ++r) {
    const sim::Scenario s = WithReference(scene, o.references[r]);
    for (size_t m = 0; m < o.methods.size(); ++m) {
      const auto planner = planner::MakePlanner(o.methods[m], s.planner);
      sim::MissionResult result = sim::RunMission(s, *planner);
      Cell& cell = (*cells)[r][m];
      cell.runs.push_back(sim::ComputeMetrics(s, result));
      if (cell.runs.size() == 1) cell.first = std::move(result);
    }
  }
}

std::string Line(const Cell& c) {
  const CellFigures f = Figures(c);
  char b[256];
  std::snprintf(b, sizeof(b),
                "%6d  %-8s %-9s %3d/%-3zu %5d %5d %8.4f %8.3f %8.4f %10.3f %10.3f %9.4f %8.2f\n",
                c.robots, c.reference.c_str(), c.method.c_str(), f.successes, c.runs.size(),
                f.collisions, f.stuck, f.goal_median_m, f.clearance_min_m, f.inter_robot_max_m,
                f.mission_median_ms, f.mission_p90_ms, f.solve_median_ms, f.length_median_m);
  return b;
}

constexpr const char* kHeader =
    "robots  ref      method    success  coll stuck  goal m  clear m   IRE m  mission ms"
    "    p90 ms  solve ms  length m\n";

std::string Legend() {
  return "success: reached the goal (within the loop's tolerance) with no collision; coll: runs\n"
         "that cut into the bubble (with footprints: the payload's or a robot's disc), margin not\n"
         "counted; stuck: runs that never reached the goal; goal m: median\n"
         "final distance; clear m: smallest clearance of any run (< 0: a collision); IRE m: largest\n"
         "inter-robot distance error of any run; mission ms: median and p90 of a mission's solver\n"
         "time; solve ms: median of the runs' median re-plan; length m: median over successes.\n";
}

// Every cell of one family: [robots][reference][method].
using FamilyCells = std::vector<std::vector<std::vector<Cell>>>;

FamilyCells RunFamily(const std::string& family, const ScenesOptions& o, std::ostream* progress) {
  FamilyCells cells(o.robots.size());
  for (size_t n = 0; n < o.robots.size(); ++n) {
    cells[n].assign(o.references.size(), std::vector<Cell>(o.methods.size()));
    for (size_t r = 0; r < o.references.size(); ++r) {
      for (size_t m = 0; m < o.methods.size(); ++m) {
        cells[n][r][m] = Cell{family, o.references[r], o.methods[m], o.robots[n], {}, {}};
      }
    }
    for (int k = 0; k < o.seeds; ++k) {
      const SceneSpec spec{family, o.robots[n], static_cast<uint64_t>(o.first_seed) + k};
      if (!o.write_dir.empty()) {
        std::string file = SceneName(spec);
        std::replace(file.begin(), file.end(), '/', '_');
        WriteTextFile("--write-scenes", o.write_dir + "/" + file + ".yaml", SceneYaml(spec));
      }
      RunScene(MakeScene(spec), o, &cells[n]);
      if (progress) *progress << "  " << SceneName(spec) << " done\n" << std::flush;
    }
  }
  return cells;
}

void PrintFamily(const FamilyCells& cells, std::ostream& out) {
  out << "\n" << cells[0][0][0].family << " (" << cells[0][0][0].runs.size()
      << " seeds per team size)\n" << kHeader;
  for (const auto& by_robots : cells) {
    for (const auto& by_reference : by_robots) {
      for (const Cell& c : by_reference) out << Line(c);
    }
  }
}

// The success rate of each method over every team size, per family and reference.
void PrintSummary(const std::vector<FamilyCells>& families, const ScenesOptions& o,
                  std::ostream& out) {
  out << "\nsummary: success rate over " << o.robots.size() << " team sizes x " << o.seeds
      << " seeds, per reference\n" << "family          ref     ";
  for (const std::string& m : o.methods) out << std::string(10 - std::min<size_t>(9, m.size()), ' ') << m;
  out << "   best\n";
  for (const FamilyCells& f : families) {
    for (size_t r = 0; r < o.references.size(); ++r) {
      char b[64];
      std::snprintf(b, sizeof(b), "%-15s %-8s", f[0][0][0].family.c_str(), o.references[r].c_str());
      out << b;
      std::vector<double> rates;
      for (size_t m = 0; m < o.methods.size(); ++m) {
        int ok = 0, all = 0;
        for (const auto& by_robots : f) {
          ok += Figures(by_robots[r][m]).successes;
          all += static_cast<int>(by_robots[r][m].runs.size());
        }
        rates.push_back(100.0 * ok / all);
        std::snprintf(b, sizeof(b), "%9.0f%%", rates.back());
        out << b;
      }
      const double best = *std::max_element(rates.begin(), rates.end());
      std::string winners;
      for (size_t m = 0; m < rates.size(); ++m) {
        if (rates[m] == best) winners += (winners.empty() ? "" : ",") + o.methods[m];
      }
      out << "   " << winners << "\n";
    }
  }
}

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

// The first scene of the family's first team size, every method's centroid path on it.
void DrawFamily(const FamilyCells& cells, size_t reference, const ScenesOptions& o) {
  const std::vector<Cell>& row = cells[0][reference];
  const SceneSpec spec{row[0].family, row[0].robots, static_cast<uint64_t>(o.first_seed)};
  const sim::Scenario scene = MakeScene(spec);
  const double safety = scene.planner.problem.system_radius_m +
                        scene.planner.problem.safety_margin_m;
  MapSpec map;
  map.title = SceneName(spec) + ", " + o.references[reference] + " reference: centroid paths";
  for (size_t m = 0; m < row.size(); ++m) {
    MapPath path{row[m].method + (Success(row[m].runs[0]) ? "" : " (failed)"), {},
                 kColors[m % 6], 1.5, true};
    for (const Pose2& p : row[m].first.path_W) path.points.push_back({p.x_m, p.y_m});
    map.paths.push_back(path);
  }
  for (const planner::Obstacle& ob : scene.task.obstacles) {
    map.circles.push_back({ob.center_W, ob.radius_m + safety, "none", "#bbbbbb", true});
    map.circles.push_back({ob.center_W, ob.radius_m, "#444444", "#444444", false});
  }
  map.circles.push_back({{0.0, 0.0}, safety, "none", "#d62728", true});
  map.markers.push_back({"start", {0.0, 0.0}, "#d62728"});
  map.markers.push_back({"goal", {scene.task.goal_W.x_m, scene.task.goal_W.y_m}, "#000000"});
  WriteTextFile("--svg-dir",
                o.svg_dir + "/scenes_" + row[0].family + "_" + o.references[reference] + ".svg",
                RenderMapSvg(map));
}

void CellJson(const Cell& c, JsonWriter* w) {
  const CellFigures f = Figures(c);
  w->BeginObject().Key("family").String(c.family).Key("robots").Integer(c.robots);
  w->Key("reference").String(c.reference).Key("method").String(c.method);
  w->Key("scenes").Integer(static_cast<long long>(c.runs.size()));
  w->Key("successes").Integer(f.successes).Key("collisions").Integer(f.collisions);
  w->Key("stuck").Integer(f.stuck).Key("distance_to_goal_m_median").Number(f.goal_median_m);
  w->Key("min_clearance_m");
  if (std::isfinite(f.clearance_min_m)) {
    w->Number(f.clearance_min_m);
  } else {
    w->Null();
  }
  w->Key("max_inter_robot_error_m").Number(f.inter_robot_max_m);
  w->Key("mission_solve_ms_median").Number(f.mission_median_ms);
  w->Key("mission_solve_ms_p90").Number(f.mission_p90_ms);
  w->Key("solve_ms_median").Number(f.solve_median_ms);
  w->Key("path_length_m_median").Number(f.length_median_m).EndObject();
}

std::string ScenesJson(const std::vector<FamilyCells>& families) {
  JsonWriter w;
  w.BeginArray();
  for (const FamilyCells& f : families) {
    for (const auto& by_robots : f) {
      for (const auto& by_reference : by_robots) {
        for (const Cell& c : by_reference) CellJson(c, &w);
      }
    }
  }
  w.EndArray();
  return w.str() + "\n";
}

}  // namespace

int Scenes(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  ScenesOptions o;
  Flags flags = ScenesFlags(&o);
  ParseCommand(&flags, args);
  CheckOptions(o);
  out << "scenes: " << o.families.size() << " families x " << o.robots.size()
      << " team sizes x " << o.seeds << " seeds (" << o.first_seed << ".." << o.first_seed + o.seeds - 1
      << ") x " << o.references.size() << " references x " << o.methods.size()
      << " methods, offline, interleaved scene by scene\n";
  std::vector<FamilyCells> families;
  for (const std::string& family : o.families) {
    families.push_back(RunFamily(family, o, o.quiet ? nullptr : &err));
    PrintFamily(families.back(), out);
    out << std::flush;
  }
  out << "\n" << Legend();
  PrintSummary(families, o, out);
  if (!o.json.empty()) WriteTextFile("--json", o.json, ScenesJson(families));
  if (!o.svg_dir.empty()) {
    for (const FamilyCells& f : families) {
      for (size_t r = 0; r < o.references.size(); ++r) DrawFamily(f, r, o);
    }
    out << "maps: " << o.svg_dir << "/scenes_FAMILY_REFERENCE.svg\n";
  }
  return 0;
}

std::string ScenesUsage() {
  ScenesOptions o;
  return ScenesFlags(&o).Usage();
}

}  // namespace haul::bench
