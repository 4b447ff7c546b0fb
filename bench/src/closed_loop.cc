#include "closed_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>

#include <unistd.h>

#include "compare.h"
#include "flags.h"
#include "haul/bench/launch.h"
#include "haul/common/json_writer.h"
#include "haul/common/process.h"
#include "haul/planner/methods.h"
#include "haul/sim/metrics.h"
#include "launch_options.h"

namespace haul::bench {
namespace {

// The paper's Table III (Experiment 2, Gazebo). The paper names no MPC variant there, so its
// MPC-C row stands beside both mpc-c-*, its MPC-P row beside both mpc-p-*.
struct PaperRow {
  const char* prefix;  // the methods it stands beside
  double deviation_m, max_inter_robot_m, length_m, goal_m;
};
constexpr PaperRow kTable3[] = {
    {"fg", 0.015, 0.016, 5.824, 0.017},
    {"mpc-c", 0.017, 0.05, 5.825, 0.026},
    {"mpc-p", 0.019, 0.05, 5.825, 0.023},
};

const PaperRow* PaperFor(const std::string& method, const std::string& paper) {
  if (paper != "exp2") return nullptr;
  for (const PaperRow& r : kTable3) {
    if (method.rfind(r.prefix, 0) == 0) return &r;
  }
  return nullptr;
}

double Median(std::vector<double> v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : sim::Summarize(v).median_ms;
}

struct MethodFigures {
  int runs = 0, reached = 0, collisions = 0, crashed = 0;
  double goal_m = 0, deviation_m = 0, ire_max_m = 0, ire_median_m = 0, ire_mean_m = 0;
  double clearance_m = std::numeric_limits<double>::infinity(), length_m = 0;
  double solve_median_ms = 0, solve_p99_ms = 0;
};

// Goal, deviation and inter-robot medians are over the runs that reached the goal: a run that
// never arrives has no final error to compare (it is counted in `reached`).
MethodFigures Figures(const std::string& method, const std::vector<ClosedLoopRun>& runs) {
  MethodFigures f;
  std::vector<double> goal, deviation, ire, ire_mean, length, solves;
  for (const ClosedLoopRun& r : runs) {
    if (r.method != method) continue;
    ++f.runs;
    f.crashed += r.crashed ? 1 : 0;
    f.collisions += r.metrics.collision_free ? 0 : 1;
    f.clearance_m = std::min(f.clearance_m, r.metrics.min_clearance_m);
    f.ire_max_m = std::max(f.ire_max_m, r.metrics.max_inter_robot_error_m);
    solves.insert(solves.end(), r.solve_ms.begin(), r.solve_ms.end());
    if (!r.metrics.reached_goal) continue;
    ++f.reached;
    goal.push_back(r.metrics.distance_to_goal_m);
    deviation.push_back(r.metrics.avg_deviation_m);
    ire.push_back(r.metrics.max_inter_robot_error_m);
    ire_mean.push_back(r.metrics.mean_inter_robot_error_m);
    length.push_back(r.metrics.path_length_m);
  }
  f.goal_m = Median(goal);
  f.deviation_m = Median(deviation);
  f.ire_median_m = Median(ire);
  f.ire_mean_m = Median(ire_mean);
  f.length_m = Median(length);
  const sim::TimeStats t = sim::Summarize(solves);
  f.solve_median_ms = t.median_ms;
  f.solve_p99_ms = t.p99_ms;
  return f;
}

}  // namespace

std::string ClosedLoopTable(const std::vector<std::string>& methods,
                            const std::vector<ClosedLoopRun>& runs, const std::string& paper) {
  std::string t =
      "method    reached  goal m   dev m  IRE max m  IRE med m  IRE mean m  clear m  coll  "
      "length m  solve ms med / p99  crashed";
  if (paper == "exp2") t += "   | paper (Table III): dev m  IRE max m  length m  goal m";
  t += "\n";
  for (const std::string& m : methods) {
    const MethodFigures f = Figures(m, runs);
    char b[320];
    std::snprintf(b, sizeof(b),
                  "%-9s %3d/%-3d %7.4f %7.4f %10.4f %10.4f %11.4f %8.3f %5d %9.3f %9.4f / %-7.4f %4d",
                  m.c_str(), f.reached, f.runs, f.goal_m, f.deviation_m, f.ire_max_m,
                  f.ire_median_m, f.ire_mean_m, f.clearance_m, f.collisions, f.length_m,
                  f.solve_median_ms, f.solve_p99_ms, f.crashed);
    t += b;
    if (const PaperRow* p = PaperFor(m, paper)) {
      std::snprintf(b, sizeof(b), "   |                    %6.3f %10.3f %9.3f %7.3f",
                    p->deviation_m, p->max_inter_robot_m, p->length_m, p->goal_m);
      t += b;
    }
    t += "\n";
  }
  return t +
         "(goal, dev, IRE med/mean and length: medians over the runs that reached the goal; IRE "
         "max: largest of any run;\n clear: smallest of any run, inf without obstacles; solve: "
         "over every re-plan of every run)\n";
}

namespace {

// The method with the smallest value of `pick` (NaN, i.e. no run reached the goal, loses).
std::string Best(const std::vector<std::string>& methods, const std::vector<ClosedLoopRun>& runs,
                 double (*pick)(const MethodFigures&)) {
  std::string best;
  double value = std::numeric_limits<double>::infinity();
  for (const std::string& m : methods) {
    const double v = pick(Figures(m, runs));
    if (std::isfinite(v) && v < value) value = v, best = m;
  }
  char b[64];
  std::snprintf(b, sizeof(b), " (%.4f m)", value);
  return best.empty() ? "none reached the goal" : best + b;
}

}  // namespace

std::string ClosedLoopVerdict(const std::vector<std::string>& methods,
                              const std::vector<ClosedLoopRun>& runs, const std::string& paper) {
  std::string v = "best (median over the runs that reached the goal):\n";
  v += "  avg deviation:         " +
       Best(methods, runs, [](const MethodFigures& f) { return f.deviation_m; }) + "\n";
  v += "  max inter-robot error: " +
       Best(methods, runs, [](const MethodFigures& f) { return f.ire_median_m; }) + "\n";
  v += "  distance to goal:      " +
       Best(methods, runs, [](const MethodFigures& f) { return f.goal_m; }) + "\n";
  const PaperRow* p = PaperFor("fg", paper);
  if (p == nullptr || std::find(methods.begin(), methods.end(), "fg") == methods.end()) return v;
  const MethodFigures f = Figures("fg", runs);
  const auto under = [](double ours, double theirs) {
    return std::string(ours < theirs ? "under" : "NOT under");
  };
  char b[256];
  std::snprintf(b, sizeof(b),
                "fg against the paper's row: deviation %.4f %s %.3f, IRE (largest) %.4f %s %.3f, "
                "goal %.4f %s %.3f\n",
                f.deviation_m, under(f.deviation_m, p->deviation_m).c_str(), p->deviation_m,
                f.ire_max_m, under(f.ire_max_m, p->max_inter_robot_m).c_str(),
                p->max_inter_robot_m, f.goal_m, under(f.goal_m, p->goal_m).c_str(), p->goal_m);
  return v + b;
}

}  // namespace haul::bench

namespace haul::bench {
namespace {

struct ClosedLoopOptions {
  TeamRun run;  // team, scenario, bus, timeout, bin dir; out_dir is the whole report's
  std::vector<std::string> methods = planner::PlannerMethods();
  int seeds = 3;
  int first_seed = 1;
  std::string paper;
  std::string json;
  bool quiet = false;
};

Flags ClosedLoopFlags(ClosedLoopOptions* o) {
  Flags flags("haul-bench",
              "closed-loop --config TEAM.yaml --scenario SIM.yaml --out DIR [--methods LIST]\n"
              "           [--seeds N] [--first-seed S] [--paper NAME] [--bus auto|SPEC]\n"
              "           [--timeout-s S] [--bin-dir DIR] [--json OUT] [--quiet]");
  TeamRun* r = &o->run;
  flags.Text("--config", "TEAM.yaml", &r->team_file, "team file (as haul-launch)").Require()
      .Text("--scenario", "SIM.yaml", &r->scenario_file, "haul-sim scenario (as haul-launch)")
      .Require()
      .Text("--out", "DIR", &r->out_dir, "report directory: one DIR/METHOD-sSEED/ per run")
      .Require()
      .Custom("--methods", "LIST", NameList(&o->methods),
              "default all: fg,mpc-c-g,mpc-c-gf,mpc-p-g,mpc-p-gf")
      .Integer("--seeds", "N", &o->seeds, kCount, "runs per method, plant seeds S..S+N-1 (3)")
      .Integer("--first-seed", "S", &o->first_seed, kCount, "the first plant seed (1)")
      .Text("--paper", "NAME", &o->paper, "exp2: print the paper's Table III beside ours")
      .Text("--bus", "SPEC", &r->bus,
            "auto (default: socketcan:vcan0 when the host has it, else a fresh\n"
            "userspace bus per run), socketcan:IFACE or unixbus:NAME")
      .Number("--timeout-s", "S", &r->timeout_s, Bound{1.0, 86400.0, "s"},
              "a run that has not ended after S s is stopped and counts as not reached (150)")
      .Text("--bin-dir", "DIR", &r->bin_dir, "the haul binaries (default: this build tree)")
      .Text("--json", "OUT", &o->json, "every run's figures and each method's, as JSON")
      .Switch("--quiet", &o->quiet, "no progress on stderr (haul-launch's or the runs')");
  return flags;
}

void CheckOptions(const ClosedLoopOptions& o) {
  CheckMethods(o.methods);
  if (!o.paper.empty() && o.paper != "exp2") {
    throw UsageError("--paper: unknown '" + o.paper + "' (known: exp2)");
  }
}

// One run of `method` on plant seed `seed`, its report in OUT/METHOD-sSEED/.
ClosedLoopRun RunOnce(const ClosedLoopOptions& o, const std::string& method, uint64_t seed,
                      int index, std::ostream& err) {
  TeamRun run = o.run;
  run.out_dir = o.run.out_dir + "/" + method + "-s" + std::to_string(seed);
  run.planner_args.insert(run.planner_args.end(), {"--method", method});
  run.sim_seed = seed;
  if (run.bus == "auto" && internal::ChooseBus("auto").rfind("unixbus:", 0) == 0) {
    run.bus = "unixbus:haul-cl-" + std::to_string(getpid()) + "-" + std::to_string(index);
  }
  std::ostringstream launch_log;  // haul-launch's progress: kept out of the table's way
  const TeamRunResult result = RunTeam(run, o.quiet ? launch_log : err);
  ClosedLoopRun r{method, seed, result.metrics, result.solve_ms,
                  result.any_crashed || result.planner_exit != 0};
  return r;
}

void RunJson(const ClosedLoopRun& r, JsonWriter* w) {
  const RunMetrics& m = r.metrics;
  w->BeginObject().Key("method").String(r.method).Key("seed").Integer(
      static_cast<long long>(r.seed));
  w->Key("reached_goal").Bool(m.reached_goal).Key("distance_to_goal_m").Number(
      m.distance_to_goal_m);
  w->Key("avg_deviation_m").Number(m.avg_deviation_m);
  w->Key("max_inter_robot_error_m").Number(m.max_inter_robot_error_m);
  w->Key("mean_inter_robot_error_m").Number(m.mean_inter_robot_error_m);
  w->Key("path_length_m").Number(m.path_length_m).Key("min_clearance_m");
  std::isfinite(m.min_clearance_m) ? w->Number(m.min_clearance_m) : w->Null();
  const sim::TimeStats t = sim::Summarize(r.solve_ms);
  w->Key("collision_free").Bool(m.collision_free).Key("duration_s").Number(m.duration_s);
  w->Key("solve_ms").BeginObject().Key("median").Number(t.median_ms).Key("p99").Number(t.p99_ms);
  w->Key("count").Integer(static_cast<long long>(r.solve_ms.size())).EndObject();
  w->Key("crashed").Bool(r.crashed).EndObject();
}

std::string ClosedLoopJson(const std::vector<ClosedLoopRun>& runs) {
  JsonWriter w;
  w.BeginArray();
  for (const ClosedLoopRun& r : runs) RunJson(r, &w);
  w.EndArray();
  return w.str() + "\n";
}

std::string ProgressLine(const ClosedLoopRun& r, int done, int total) {
  char b[256];
  std::snprintf(b, sizeof(b),
                "closed-loop: run %d/%d %s seed %llu: %s, goal %.4f m, IRE %.4f m, %.1f s%s\n",
                done, total, r.method.c_str(), static_cast<unsigned long long>(r.seed),
                r.metrics.reached_goal ? "reached" : "NOT reached", r.metrics.distance_to_goal_m,
                r.metrics.max_inter_robot_error_m, r.metrics.duration_s,
                r.crashed ? ", a process crashed or the planner failed" : "");
  return b;
}

}  // namespace

int ClosedLoop(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  ClosedLoopOptions o;
  Flags flags = ClosedLoopFlags(&o);
  ParseCommand(&flags, args);
  CheckOptions(o);
  internal::MakeDirs(o.run.out_dir);
  const int total = o.seeds * static_cast<int>(o.methods.size());
  std::vector<ClosedLoopRun> runs;
  const StopSignal& stop = StopSignal::Install();
  for (int k = 0; k < o.seeds && !stop.Requested(); ++k) {
    for (const std::string& method : o.methods) {
      if (stop.Requested()) break;
      runs.push_back(RunOnce(o, method, o.first_seed + k, static_cast<int>(runs.size()), err));
      if (!o.quiet) err << ProgressLine(runs.back(), static_cast<int>(runs.size()), total);
    }
  }
  out << "closed loop: " << o.run.team_file << " with " << o.run.scenario_file << ", "
      << runs.size() << " runs (" << o.seeds << " plant seeds from " << o.first_seed
      << " x " << o.methods.size() << " methods, interleaved)\n"
      << ClosedLoopTable(o.methods, runs, o.paper) << ClosedLoopVerdict(o.methods, runs, o.paper)
      << "reports: " << o.run.out_dir << "/METHOD-sSEED/\n";
  if (!o.json.empty()) WriteTextFile("--json", o.json, ClosedLoopJson(runs));
  if (stop.Requested()) return kExitRuntime;
  return static_cast<int>(runs.size()) == total ? kExitOk : kExitRuntime;
}

std::string ClosedLoopUsage() {
  ClosedLoopOptions o;
  return ClosedLoopFlags(&o).Usage();
}

}  // namespace haul::bench
