#include "sweep.h"

#include <cstdio>
#include <functional>
#include <memory>
#include <ostream>

#include "flags.h"
#include "haul/common/yaml_config.h"
#include "haul/planner/methods.h"
#include "haul/planner/mpc.h"
#include "haul/sim/metrics.h"
#include "haul/sim/mission.h"
#include "haul/sim/scenario.h"
#include "haul/common/json_writer.h"

namespace haul::bench {
namespace {

using Parameters = std::map<std::string, double>;
using Axis = std::pair<std::string, std::vector<double>>;

// The parameters a grid may sweep for `method`, in the order the axes are run.
std::vector<std::string> TuningKeys(const std::string& method) {
  if (method == "fg") {
    return {"state_sigma",  "terminal_sigma", "control_sigma",
            "motion_sigma", "obstacle_sigma", "tolerance"};
  }
  return {"w_state", "w_terminal", "w_control", "w_motion", "w_obstacle", "tolerance"};
}

// Applies one parameter set and builds the planner.
std::unique_ptr<planner::Planner> MakeTuned(const std::string& method, const Parameters& p,
                                            const sim::Scenario& scenario) {
  auto get = [&](const char* key, double fallback) {
    const auto it = p.find(key);
    return it == p.end() ? fallback : it->second;
  };
  if (method == "fg") {
    planner::FactorGraphOptions o = scenario.planner;
    planner::NoiseSigmas& n = o.problem.noise;
    n.state[0] = n.state[1] = get("state_sigma", n.state[0]);
    n.terminal[0] = n.terminal[1] = get("terminal_sigma", n.terminal[0]);
    n.control[0] = n.control[1] = get("control_sigma", n.control[0]);
    n.motion[0] = n.motion[1] = get("motion_sigma", n.motion[0]);
    n.obstacle = get("obstacle_sigma", n.obstacle);
    o.solver.function_tolerance = o.solver.parameter_tolerance =
        get("tolerance", o.solver.function_tolerance);
    return std::make_unique<planner::FactorGraphPlanner>(o);
  }
  planner::MpcOptions o = planner::MpcPresetOptions(method, scenario.planner.problem);
  o.max_evaluations = scenario.planner.solver.max_iterations;
  o.weights.state = get("w_state", o.weights.state);
  o.weights.terminal = get("w_terminal", o.weights.terminal);
  o.weights.control = get("w_control", o.weights.control);
  o.weights.motion = get("w_motion", o.weights.motion);
  o.weights.obstacle = get("w_obstacle", o.weights.obstacle);
  o.relative_tolerance = o.absolute_tolerance = o.constraint_tolerance =
      get("tolerance", o.relative_tolerance);
  return std::make_unique<planner::MpcPlanner>(method, o);
}

std::vector<Axis> ReadAxes(const YamlNode& node, const std::string& method) {
  node.ExpectMap();
  std::vector<Axis> axes;
  for (const std::string& key : TuningKeys(method)) {
    const auto child = node.OptionalChild(key);
    if (!child) continue;
    Axis axis{key, {}};
    for (const YamlNode& v : child->Elements()) {
      axis.second.push_back(v.AsBounded(bounds::kTuningValue));
    }
    if (axis.second.empty()) child->Fail("expected at least one value, got an empty list");
    axes.push_back(axis);
  }
  double points = 1.0;  // the Cartesian product is run in full: it must be able to finish
  for (const Axis& a : axes) points *= static_cast<double>(a.second.size());
  if (!InBound(points, bounds::kSweepPoints)) {
    node.Fail("the grid has " + ShortNumber(points) + " points; expected " +
              DescribeBound(bounds::kSweepPoints));
  }
  return axes;
}

void CheckKeys(const YamlNode& node, const std::string& method) {
  node.ExpectKeys(TuningKeys(method));
}

// Calls `visit` with every point of the Cartesian product of `axes`.
void ForEachPoint(const std::vector<Axis>& axes, size_t depth, Parameters* point,
                  const std::function<void(const Parameters&)>& visit) {
  if (depth == axes.size()) {
    visit(*point);
    return;
  }
  for (double v : axes[depth].second) {
    (*point)[axes[depth].first] = v;
    ForEachPoint(axes, depth + 1, point, visit);
  }
}

double RankValue(const SweepEntry& e, const std::string& rank_by) {
  if (rank_by == "distance_to_goal") return e.distance_to_goal_m;
  if (rank_by == "avg_deviation") return e.avg_deviation_m;
  if (rank_by == "path_length") return e.path_length_m;
  return e.time_ms;
}

std::string Describe(const Parameters& p) {
  std::string s;
  for (const auto& [k, v] : p) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%s%s=%g", s.empty() ? "" : " ", k.c_str(), v);
    s += buffer;
  }
  return s.empty() ? "(preset)" : s;
}

SweepCriteria ReadCriteria(const YamlNode& root) {
  SweepCriteria criteria;
  if (const auto c = root.OptionalChild("criteria")) {
    c->ExpectKeys({"max_distance_to_goal_m", "max_time_ms", "require_collision_free"});
    criteria.max_distance_to_goal_m = c->BoundedOr("max_distance_to_goal_m", bounds::kToleranceM,
                                                   criteria.max_distance_to_goal_m);
    criteria.max_time_ms = c->BoundedOr("max_time_ms", bounds::kSolveTimeMs, criteria.max_time_ms);
    criteria.require_collision_free =
        c->BoolOr("require_collision_free", criteria.require_collision_free);
  }
  return criteria;
}

std::string ReadRankBy(const YamlNode& root) {
  const std::string rank_by = root.StringOr("rank_by", "time");
  if (rank_by != "time" && rank_by != "distance_to_goal" && rank_by != "avg_deviation" &&
      rank_by != "path_length") {
    root.Child("rank_by").Fail(
        "expected time, distance_to_goal, avg_deviation or path_length, got " + rank_by);
  }
  return rank_by;
}

// One mission of `method` tuned with `p`, judged by the criteria.
SweepEntry RunPoint(const std::string& method, const Parameters& p, const sim::Scenario& scenario,
                    const SweepCriteria& criteria) {
  auto planner = MakeTuned(method, p, scenario);
  const sim::MissionResult mission = sim::RunMission(scenario, *planner);
  const sim::Metrics m = sim::ComputeMetrics(scenario, mission);
  SweepEntry e{method,
               p,
               false,
               m.solve_time.total_ms,
               m.distance_to_goal_m,
               m.avg_deviation_m,
               m.path_length_m,
               m.collision_free};
  e.passed = m.reached_goal && e.distance_to_goal_m < criteria.max_distance_to_goal_m &&
             e.time_ms <= criteria.max_time_ms &&
             (!criteria.require_collision_free || e.collision_free);
  return e;
}

// Appends `e`, keeping its method's best passing set by `rank_by`; returns its index.
size_t AddEntry(const SweepEntry& e, const std::string& rank_by, SweepResult* result) {
  result->entries.push_back(e);
  const size_t index = result->entries.size() - 1;
  const auto best = result->best.find(e.method);
  if (e.passed && (best == result->best.end() ||
                   RankValue(e, rank_by) < RankValue(result->entries[best->second], rank_by))) {
    result->best[e.method] = index;
  }
  return index;
}

}  // namespace

SweepResult RunSweepFile(const std::string& grid_file, std::ostream* progress) {
  const YamlNode root = YamlNode::LoadFile(grid_file);
  root.ExpectKeys({"scenario", "criteria", "rank_by", "methods"});
  const sim::Scenario scenario =
      sim::LoadScenario(ResolveRelativeTo(grid_file, root.String("scenario")));
  const SweepCriteria criteria = ReadCriteria(root);
  const std::string rank_by = ReadRankBy(root);
  SweepResult result;
  const YamlNode methods = root.Child("methods");
  methods.ExpectMap();
  for (const std::string& method : planner::PlannerMethods()) {
    const auto grid = methods.OptionalChild(method);
    if (!grid) continue;
    CheckKeys(*grid, method);
    Parameters point;
    ForEachPoint(ReadAxes(*grid, method), 0, &point, [&](const Parameters& p) {
      const size_t index = AddEntry(RunPoint(method, p, scenario, criteria), rank_by, &result);
      if (progress != nullptr) {
        *progress << "  sweep " << method << " #" << index + 1 << " " << Describe(p) << ": "
                  << (result.entries[index].passed ? "pass" : "fail") << "\n"
                  << std::flush;
      }
    });
  }
  // Methods named in the grid but unknown are typos: name them.
  methods.ExpectKeys({"fg", "mpc-c-g", "mpc-c-gf", "mpc-p-g", "mpc-p-gf"});
  return result;
}

namespace {

struct SweepOptions {
  std::string grid;
  std::string json;
  bool quiet = false;
};

Flags SweepFlags(SweepOptions* o) {
  Flags flags("haul-bench", "sweep --grid FILE [--json OUT] [--quiet]");
  flags.Text("--grid", "FILE", &o->grid,
             "the grid (format in bench/src/sweep.h and bench/scenarios/README.md)").Require()
      .Text("--json", "OUT", &o->json, "best set per method as JSON")
      .Switch("--quiet", &o->quiet, "no progress on stderr");
  return flags;
}

}  // namespace

std::string SweepUsage() {
  SweepOptions o;
  return SweepFlags(&o).Usage();
}

int Sweep(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  SweepOptions o;
  Flags flags = SweepFlags(&o);
  ParseCommand(&flags, args);
  SweepResult result;
  try {
    result = RunSweepFile(o.grid, o.quiet ? nullptr : &err);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  out << "sweep: best set per method (passing sets / sets tried)\n";
  std::map<std::string, std::pair<int, int>> counts;
  for (const SweepEntry& e : result.entries) {
    counts[e.method].second++;
    counts[e.method].first += e.passed ? 1 : 0;
  }
  JsonWriter w;
  w.BeginArray();
  for (const auto& [method, count] : counts) {
    char line[160];
    std::snprintf(line, sizeof(line), "  %-9s %4d / %-4d ", method.c_str(), count.first,
                  count.second);
    out << line;
    const auto best = result.best.find(method);
    w.BeginObject().Key("method").String(method).Key("tried").Integer(count.second);
    w.Key("passed").Integer(count.first);
    if (best == result.best.end()) {
      out << "no set met the criteria\n";
      w.Key("best").Null().EndObject();
      continue;
    }
    const SweepEntry& e = result.entries[best->second];
    std::snprintf(line, sizeof(line),
                  "time %.3f ms, goal %.4f m, dev %.3f m, length %.3f m: ", e.time_ms,
                  e.distance_to_goal_m, e.avg_deviation_m, e.path_length_m);
    out << line << Describe(e.parameters) << "\n";
    w.Key("best").BeginObject();
    for (const auto& [k, v] : e.parameters) w.Key(k).Number(v);
    w.EndObject()
        .Key("time_ms")
        .Number(e.time_ms)
        .Key("distance_to_goal_m")
        .Number(e.distance_to_goal_m);
    w.Key("avg_deviation_m").Number(e.avg_deviation_m).Key("path_length_m").Number(e.path_length_m);
    w.EndObject();
  }
  w.EndArray();
  if (!o.json.empty()) WriteTextFile("--json", o.json, w.str() + "\n");
  return 0;
}

}  // namespace haul::bench
