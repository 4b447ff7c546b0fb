#include "compare.h"

#include <cstdio>
#include <functional>
#include <map>
#include <ostream>

#include "flags.h"
#include "haul/common/bounds.h"
#include "haul/common/yaml_config.h"
#include "haul/planner/methods.h"
#include "haul/common/json_writer.h"
#include "report.h"
#include "svg_plot.h"

namespace haul::bench {
namespace {

// The paper's Table I (MPC variants; the paper gives no fg column there).
struct PaperRow {
  const char* method;
  double time_ms, deviation_m, goal_m, length_m;
  bool obstacle_free;
};
constexpr PaperRow kPaperTable1[] = {
    {"mpc-c-g", 34.93, 0.02, 0.003, 9.04, true},
    {"mpc-c-gf", 89.28, 0.02, 0.028, 8.99, false},
    {"mpc-p-g", 23.95, 0.08, 0.006, 9.37, true},
    {"mpc-p-gf", 55.584, 0.10, 0.062, 9.15, false},
};

const PaperRow* PaperFor(const std::string& method) {
  for (const PaperRow& r : kPaperTable1) {
    if (method == r.method) return &r;
  }
  return nullptr;
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string Pad(const std::string& s, size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

// The flags table1 and scalability share.
struct CompareOptions {
  std::string scenario;  // empty: bench/scenarios/exp1_table1.yaml
  int repeat = 5;
  std::string json;
  bool quiet = false;
  std::vector<int> robots = {4, 8, 16, 32, 64, 128};
  std::vector<int> obstacles = {1, 2, 3, 4, 5, 6, 7};
  std::vector<std::string> methods = {"fg", "mpc-c-g", "mpc-p-g"};
  std::string svg_dir;
};

Flags Table1Flags(CompareOptions* o) {
  Flags flags("haul-bench", "table1 [--scenario FILE] [--repeat K] [--json OUT] [--quiet]");
  flags.Text("--scenario", "FILE", &o->scenario,
             "default bench/scenarios/exp1_table1.yaml (the paper's straight reference)")
      .Integer("--repeat", "K", &o->repeat, kCount,
               "interleaved runs per method (default 5); times are medians")
      .Text("--json", "OUT", &o->json, "a list of objects with the run --json keys, one per method")
      .Switch("--quiet", &o->quiet, "no progress on stderr");
  return flags;
}

Flags ScalabilityFlags(CompareOptions* o) {
  Flags flags("haul-bench", "scalability [--scenario FILE] [--robots LIST] [--obstacles LIST]\n"
                            "           [--methods LIST] [--repeat K] [--json OUT] [--svg-dir DIR] [--quiet]");
  flags.Text("--scenario", "FILE", &o->scenario, "default bench/scenarios/exp1_table1.yaml")
      .Custom("--robots", "LIST", CountList(&o->robots),
              "robot counts (default 4,8,16,32,64,128; five obstacles)")
      .Custom("--obstacles", "LIST", CountList(&o->obstacles),
              "obstacle counts in 1..7 (default 1,...,7; the five paper obstacles in\n"
              "order, then (6, -0.4) and (1.5, 0.35); four robots)")
      .Custom("--methods", "LIST", NameList(&o->methods),
              "default fg,mpc-c-g,mpc-p-g (fg first: percentages are relative to it)")
      .Integer("--repeat", "K", &o->repeat, kCount,
               "interleaved runs per cell (default 5); times are medians")
      .Text("--json", "OUT", &o->json, "one object per cell and method")
      .Text("--svg-dir", "DIR", &o->svg_dir,
            "write fig4_time_vs_robots.svg and fig4_time_vs_obstacles.svg there")
      .Switch("--quiet", &o->quiet, "no progress on stderr");
  return flags;
}

sim::Scenario LoadScenarioFlag(const CompareOptions& o, const std::string& fallback_name) {
  const std::string path =
      o.scenario.empty() ? std::string(HAUL_SCENARIO_DIR) + "/" + fallback_name : o.scenario;
  try {
    return sim::LoadScenario(path);
  } catch (const ConfigError& e) {
    throw UsageError(std::string(e.what()) +
                     (o.scenario.empty() ? " (give the scenario with --scenario FILE)" : ""));
  }
}

}  // namespace

void CheckMethods(const std::vector<std::string>& methods) {
  const std::vector<std::string> known = planner::PlannerMethods();
  for (const std::string& m : methods) {
    bool ok = false;
    for (const std::string& k : known) ok = ok || k == m;
    if (ok) continue;
    try {
      planner::MakePlanner(m, planner::FactorGraphOptions{});  // throws the message
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--methods: ") + e.what());
    }
  }
}

namespace {

std::function<void(const std::string&)> Progress(bool quiet, std::ostream& err) {
  if (quiet) return nullptr;
  return [&err](const std::string& line) { err << "  " << line << "\n" << std::flush; };
}

std::string JsonList(const sim::Scenario& scenario, const std::vector<MethodRuns>& runs) {
  std::string json = "[\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const Report report{scenario, runs[i].method, runs[i].last_result, runs[i].last_metrics};
    std::string object = MetricsJson(report);
    object.pop_back();  // the newline
    // Same keys as `run --json`, plus the interleaved repeats' medians.
    object.pop_back();  // the closing brace
    JsonWriter extra;
    extra.BeginObject()
        .Key("repeats")
        .Integer(static_cast<long long>(runs[i].solver_total_ms.size()))
        .Key("mission_solve_ms_median")
        .Number(runs[i].MedianSolverMs())
        .Key("mission_total_ms_median")
        .Number(runs[i].MedianTotalMs())
        .EndObject();
    json += object + "," + extra.str().substr(1) + (i + 1 < runs.size() ? ",\n" : "\n");
  }
  return json + "]\n";
}

}  // namespace

double MethodRuns::MedianSolverMs() const { return sim::Summarize(solver_total_ms).median_ms; }

double MethodRuns::MedianTotalMs() const {
  std::vector<double> totals;
  for (size_t i = 0; i < solver_total_ms.size(); ++i) {
    totals.push_back(solver_total_ms[i] + mapping_total_ms[i]);
  }
  return sim::Summarize(totals).median_ms;
}

std::vector<MethodRuns> RunInterleaved(const sim::Scenario& scenario,
                                       const std::vector<std::string>& methods, int repeats,
                                       const std::function<void(const std::string&)>& progress) {
  std::vector<MethodRuns> runs(methods.size());
  std::vector<std::unique_ptr<planner::Planner>> planners;
  for (size_t m = 0; m < methods.size(); ++m) {
    runs[m].method = methods[m];
    planners.push_back(planner::MakePlanner(methods[m], scenario.planner));
  }
  for (int r = 0; r < repeats; ++r) {
    for (size_t m = 0; m < methods.size(); ++m) {
      runs[m].last_result = sim::RunMission(scenario, *planners[m]);
      runs[m].last_metrics = sim::ComputeMetrics(scenario, runs[m].last_result);
      runs[m].solver_total_ms.push_back(runs[m].last_metrics.solve_time.total_ms);
      runs[m].mapping_total_ms.push_back(runs[m].last_metrics.mapping_time_ms);
      if (progress) {
        progress(scenario.name + " run " + std::to_string(r + 1) + "/" + std::to_string(repeats) +
                 " " + methods[m] + ": " + Format("%.3f", runs[m].solver_total_ms.back()) +
                 " ms, goal " + Format("%.4f", runs[m].last_metrics.distance_to_goal_m) + " m");
      }
    }
  }
  return runs;
}

sim::Scenario WithRobotCount(const sim::Scenario& scenario, int robots) {
  sim::Scenario s = scenario;
  s.robots.clear();
  for (int i = 0; i < robots; ++i) s.robots.push_back(scenario.robots[i % scenario.robots.size()]);
  s.name = scenario.name + "/robots=" + std::to_string(robots);
  return s;
}

sim::Scenario WithObstacleCount(const sim::Scenario& scenario, int count) {
  static const Vec2 kList[] = {{1.0, 0.4}, {2.0, -0.4}, {3.0, -0.6}, {4.0, 0.7},
                               {5.0, 0.4}, {6.0, -0.4}, {1.5, 0.35}};
  if (count < 1 || count > 7) throw UsageError("--obstacles counts must be in 1..7");
  sim::Scenario s = scenario;
  s.task.obstacles.clear();
  for (int i = 0; i < count; ++i) s.task.obstacles.push_back({kList[i], 0.0});
  s.name = scenario.name + "/obstacles=" + std::to_string(count);
  return s;
}

int Table1(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CompareOptions o;
  Flags flags = Table1Flags(&o);
  ParseCommand(&flags, args);
  const sim::Scenario scenario = LoadScenarioFlag(o, "exp1_table1.yaml");
  const int repeats = o.repeat;
  const std::vector<std::string> methods = planner::PlannerMethods();
  const auto runs =
      RunInterleaved(scenario, methods, repeats, Progress(o.quiet, err));
  out << "Table I: " << scenario.name << " (" << scenario.robots.size() << " robots, "
      << scenario.task.obstacles.size() << " obstacles, N = " << scenario.task.steps << ", "
      << repeats << " interleaved runs per method; time = median solver time of a whole mission)\n"
      << "                  ------------------ ours ------------------   "
         "------------- paper (Table I) -------------\n"
      << "method     time ms  dev m  goal m  length m  obstacle-free    "
         "time ms  dev m  goal m  length m  obstacle-free\n";
  for (const MethodRuns& r : runs) {
    const sim::Metrics& m = r.last_metrics;
    char line[256];
    std::snprintf(line, sizeof(line), "%-9s %8.3f %6.3f %7.4f %9.3f  %-13s", r.method.c_str(),
                  r.MedianSolverMs(), m.avg_deviation_m, m.distance_to_goal_m, m.path_length_m,
                  !m.reached_goal ? "no (stuck)" : (m.collision_free ? "yes" : "no"));
    out << line;
    if (const PaperRow* p = PaperFor(r.method)) {
      std::snprintf(line, sizeof(line), "   %8.2f %6.2f %7.3f %9.2f  %s", p->time_ms,
                    p->deviation_m, p->goal_m, p->length_m, p->obstacle_free ? "yes" : "no");
      out << line;
    } else {
      out << "   (the paper gives no fg column in Table I)";
    }
    out << "\n";
  }
  out << "ratios from this run (median mission solver time):\n";
  for (const MethodRuns& r : runs) {
    if (r.method == "fg") continue;
    const double ratio = r.MedianSolverMs() / runs[0].MedianSolverMs();
    out << "  " << Pad(r.method, 8) << " / fg = " << Format("%.2f", ratio) << "  (fg "
        << (ratio >= 1.0 ? Format("%.1fx faster", ratio) : Format("%.1fx slower", 1.0 / ratio))
        << ")\n";
  }
  if (!o.json.empty()) WriteTextFile("--json", o.json, JsonList(scenario, runs));
  return 0;
}

namespace {

struct Sweep {
  std::string axis;  // "robots" or "obstacles"
  std::vector<int> counts;
  std::vector<std::vector<MethodRuns>> cells;  // [count][method]
};

void PrintSweep(const Sweep& s, const std::vector<std::string>& methods, std::ostream& out) {
  out << "time (ms, median of the interleaved runs: solver + per-robot mapping) against " << s.axis
      << "\n"
      << Pad(s.axis, 9);
  for (const std::string& m : methods) out << Pad(m, 12);
  for (size_t k = 1; k < methods.size(); ++k) out << Pad("fg vs " + methods[k], 16);
  out << "   goal m (" << methods[0] << ")\n";
  for (size_t c = 0; c < s.counts.size(); ++c) {
    out << Pad(std::to_string(s.counts[c]), 9);
    for (const MethodRuns& r : s.cells[c]) out << Pad(Format("%.3f", r.MedianTotalMs()), 12);
    const double fg = s.cells[c][0].MedianTotalMs();
    for (size_t k = 1; k < methods.size(); ++k) {
      const double other = s.cells[c][k].MedianTotalMs();
      out << Pad(Format("%+.1f %%", 100.0 * (other - fg) / other), 16);
    }
    out << Pad(Format("%.4f", s.cells[c][0].last_metrics.distance_to_goal_m), 10) << "\n";
  }
  out << "(\"fg vs X\" = how much less time fg takes than X; the paper reports 38-76 % vs MPC-C "
         "and 12-56 % vs MPC-P across obstacle counts)\n";
}

void PlotSweep(const Sweep& s, const std::vector<std::string>& methods, const std::string& path) {
  PlotSpec spec;
  spec.title = "Mission time against " + s.axis + " (Fig. 4)";
  spec.x_label = s.axis == "robots" ? "robots" : "obstacles";
  spec.y_label = "time per mission (ms)";
  spec.log_x = s.axis == "robots";
  spec.log_y = true;
  for (size_t m = 0; m < methods.size(); ++m) {
    PlotSeries series{methods[m], {}, {}};
    for (size_t c = 0; c < s.counts.size(); ++c) {
      series.x.push_back(s.counts[c]);
      series.y.push_back(std::max(1e-4, s.cells[c][m].MedianTotalMs()));
    }
    spec.series.push_back(series);
  }
  WriteSvg(path, spec);
}

std::string SweepJson(const std::vector<Sweep>& sweeps, const std::vector<std::string>& methods) {
  JsonWriter w;
  w.BeginArray();
  for (const Sweep& s : sweeps) {
    for (size_t c = 0; c < s.counts.size(); ++c) {
      for (size_t m = 0; m < methods.size(); ++m) {
        const MethodRuns& r = s.cells[c][m];
        w.BeginObject().Key("sweep").String(s.axis).Key(s.axis).Integer(s.counts[c]);
        w.Key("method").String(r.method).Key("repeats").Integer(
            static_cast<long long>(r.solver_total_ms.size()));
        w.Key("time_ms_median").Number(r.MedianTotalMs());
        w.Key("solve_ms_median").Number(r.MedianSolverMs());
        w.Key("distance_to_goal_m").Number(r.last_metrics.distance_to_goal_m);
        w.Key("path_length_m").Number(r.last_metrics.path_length_m);
        w.Key("collision_free").Bool(r.last_metrics.collision_free);
        w.Key("reached_goal").Bool(r.last_metrics.reached_goal).EndObject();
      }
    }
  }
  w.EndArray();
  return w.str() + "\n";
}

}  // namespace

int Scalability(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CompareOptions o;
  Flags flags = ScalabilityFlags(&o);
  ParseCommand(&flags, args);
  const sim::Scenario base = LoadScenarioFlag(o, "exp1_table1.yaml");
  const std::vector<int>& robots = o.robots;
  for (int count : robots) {  // a team of a million would never finish
    const std::string error = BoundError(count, bounds::kRobots);
    if (!error.empty()) throw UsageError("--robots: " + error);
  }
  const std::vector<int>& obstacles = o.obstacles;
  const std::vector<std::string>& methods = o.methods;
  CheckMethods(methods);
  if (methods[0] != "fg") throw UsageError("--methods must start with fg (ratios are to fg)");
  const int repeats = o.repeat;
  const auto progress = Progress(o.quiet, err);
  std::vector<Sweep> sweeps = {{"robots", robots, {}}, {"obstacles", obstacles, {}}};
  for (Sweep& s : sweeps) {
    for (int count : s.counts) {
      const sim::Scenario scenario = s.axis == "robots"
                                         ? WithRobotCount(WithObstacleCount(base, 5), count)
                                         : WithObstacleCount(base, count);
      s.cells.push_back(RunInterleaved(scenario, methods, repeats, progress));
    }
    PrintSweep(s, methods, out);
  }
  if (!o.json.empty()) WriteTextFile("--json", o.json, SweepJson(sweeps, methods));
  if (!o.svg_dir.empty()) {
    const std::string& dir = o.svg_dir;
    PlotSweep(sweeps[0], methods, dir + "/fig4_time_vs_robots.svg");
    PlotSweep(sweeps[1], methods, dir + "/fig4_time_vs_obstacles.svg");
    out << "plots: " << dir << "/fig4_time_vs_robots.svg, " << dir
        << "/fig4_time_vs_obstacles.svg\n";
  }
  return 0;
}

std::string Table1Usage() {
  CompareOptions o;
  return Table1Flags(&o).Usage();
}

std::string ScalabilityUsage() {
  CompareOptions o;
  return ScalabilityFlags(&o).Usage();
}

}  // namespace haul::bench
