#include "haul/bench/cli.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "compare.h"
#include "flags.h"
#include "haul/common/bounds.h"
#include "haul/common/yaml_config.h"
#include "haul/planner/formation.h"
#include "haul/planner/methods.h"
#include "haul/planner/planner.h"
#include "haul/sim/metrics.h"
#include "haul/sim/mission.h"
#include "report.h"
#include "scenes_cmd.h"
#include "sweep.h"

namespace haul::bench {
namespace {

struct RunOptions {
  std::string scenario;
  std::string method = "fg";
  std::string json;
  int steps = 0;  // 0: the scenario's
  std::string loop;
  int repeat = 1;
  bool quiet = false;
};

Flags RunFlags(RunOptions* o) {
  Flags flags("haul-bench", "run --scenario FILE [--method NAME] [--json OUT] [--steps N]\n"
                            "           [--loop MODE] [--repeat K] [--quiet]");
  flags.Text("--scenario", "FILE", &o->scenario,
             "scenario YAML (format in bench/scenarios/README.md)").Require()
      .Text("--method", "NAME", &o->method,
            "planning method: fg (default), mpc-c-g, mpc-c-gf, mpc-p-g, mpc-p-gf")
      .Text("--json", "OUT", &o->json, "also write the metrics as one JSON object to OUT")
      .Integer("--steps", "N", &o->steps, bounds::kSteps, "override the scenario's number of steps N")
      .Text("--loop", "MODE", &o->loop, "override the loop: step (the paper's) or continuous")
      .Integer("--repeat", "K", &o->repeat, kCount,
               "run the mission K times in-process (warm caches); report the last run\n"
               "and every run's solver total (default 1: one cold run)")
      .Switch("--quiet", &o->quiet, "no progress on stderr");
  return flags;
}

sim::Scenario ScenarioFromFlags(const RunOptions& o) {
  sim::Scenario scenario;
  try {
    scenario = sim::LoadScenario(o.scenario);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  if (o.steps > 0) scenario.task.steps = o.steps;
  if (!o.loop.empty()) {
    try {
      scenario.loop.mode = sim::LoopModeFromName(o.loop);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--loop: ") + e.what());
    }
  }
  const std::string cost_error = sim::MissionCostError(scenario);
  if (!cost_error.empty()) throw UsageError("--steps, --loop: " + cost_error);
  return scenario;
}

std::string RepeatLine(const std::vector<double>& totals_ms) {
  const sim::TimeStats t = sim::Summarize(totals_ms);
  std::ostringstream line;
  line << "  mission solver total over " << totals_ms.size() << " runs (ms): first "
       << totals_ms.front() << ", median " << t.median_ms << ", max " << t.max_ms << "\n";
  return line.str();
}

int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  RunOptions o;
  Flags flags = RunFlags(&o);
  ParseCommand(&flags, args);
  const sim::Scenario scenario = ScenarioFromFlags(o);
  const std::string& method = o.method;
  std::unique_ptr<planner::Planner> planner;
  try {
    planner = planner::MakePlanner(method, scenario.planner);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--method: ") + e.what());
  }
  const bool quiet = o.quiet;
  const sim::ProgressFn progress = [&](int replans, const Pose2& X) {
    if (!quiet && replans % 10 == 0) {
      err << "  re-plan " << replans << ": centroid (" << X.x_m << ", " << X.y_m << ")\n";
    }
  };
  // Repeats run the same mission again in the same process (warm caches, like a planner that
  // has been running); the report is the last run's, plus every run's solver total.
  const int repeats = o.repeat;
  std::vector<double> totals_ms;
  sim::MissionResult result;
  for (int r = 0; r < repeats; ++r) {
    result = sim::RunMission(scenario, *planner, r == 0 ? progress : sim::ProgressFn{});
    totals_ms.push_back(sim::ComputeMetrics(scenario, result).solve_time.total_ms);
  }
  const sim::Metrics metrics = sim::ComputeMetrics(scenario, result);
  const Report report{scenario, method, result, metrics};
  out << MetricsTable(report);
  if (repeats > 1) out << RepeatLine(totals_ms);
  if (!o.json.empty()) WriteTextFile("--json", o.json, MetricsJson(report));
  return kExitOk;
}

// Times the per-robot mapping of one rotation and one translation phase, plus the wheel speeds
// and the team saturation, for a ring of robots.
Flags MappingFlags(int* robots, int* repeats) {
  Flags flags("haul-bench", "mapping [--robots N] [--repeats K]");
  flags.Integer("--robots", "N", robots, kCount, "team size (default 128)")
      .Integer("--repeats", "K", repeats, kCount, "repetitions to time (default 20000)");
  return flags;
}

int Mapping(const std::vector<std::string>& args, std::ostream& out) {
  int robots = 128;
  int repeats = 20000;
  Flags flags = MappingFlags(&robots, &repeats);
  ParseCommand(&flags, args);
  std::vector<planner::RobotSpec> team(robots);
  std::vector<double> headings(robots);
  for (int i = 0; i < robots; ++i) {
    const double angle = 2.0 * kPi * i / robots;
    team[i].offset_P = {0.6 * std::cos(angle), 0.6 * std::sin(angle)};
    headings[i] = 0.1 * i;
  }
  std::vector<planner::RobotMotion> motions;
  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    planner::MapRotation(0.001 * r, 0.01, team, &motions);
    checksum += planner::TeamSaturationFactor(motions, team);
    planner::MapTranslation({0.05, 0.001 * (r % 7)}, headings, &motions);
    for (int i = 0; i < robots; ++i) {
      checksum += planner::WheelSpeedsFromTwist(motions[i].twist, team[i]).left_radps;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double ns_per_robot = 1e9 * seconds / (static_cast<double>(repeats) * robots);
  out << "mapping: " << robots << " robots, " << repeats << " repeats: " << ns_per_robot
      << " ns/robot per step (rotation + translation phase, wheel speeds, saturation)"
      << " [checksum " << checksum << "]\n";
  return kExitOk;
}

}  // namespace

std::string UsageText(const std::vector<ExtraCommand>& extra) {
  RunOptions run;
  int robots = 0, repeats = 0;
  std::string extra_lines, extra_usage;
  for (const ExtraCommand& c : extra) {
    extra_lines += "  " + c.name + "  " + c.summary + "\n";
    extra_usage += "\n" + c.usage();
  }
  return "usage: haul-bench COMMAND [FLAGS]\n\n"
         "Commands:\n"
         "  run       run one offline mission and print its metrics\n"
         "  mapping   time the per-robot mapping (ns per robot)\n"
         "  table1    the paper's Table I: Experiment 1 with fg and the four MPC variants, "
         "interleaved\n"
         "  scalability  the paper's Fig. 4: time against robots and against obstacles (tables, "
         "SVG)\n"
         "  sweep     exhaustive parameter search over a YAML grid, best set per method\n"
         "  scenes    every method on the seeded hard scenes (walls, traps, a corridor, clutter)\n" +
         extra_lines + "\n" +
         RunFlags(&run).Usage() + "\n" + Table1Usage() + "\n" + ScalabilityUsage() + "\n" +
         SweepUsage() + "\n" + ScenesUsage() + extra_usage + "\n" +
         MappingFlags(&robots, &repeats).Usage() +
         "\nExit codes: 0 success, 1 run-time failure, 2 usage error (unknown flag, bad value, bad "
         "file).\n";
}

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
           const std::vector<ExtraCommand>& extra) {
  if (args.empty()) {
    err << "haul-bench: missing command\n" << UsageText(extra);
    return kExitUsage;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    out << UsageText(extra);
    return kExitOk;
  }
  try {
    for (const std::string& a : args) {
      if (a == "--help" || a == "-h") {
        out << UsageText(extra);
        return kExitOk;
      }
    }
    if (args[0] == "run") return Run(args, out, err);
    if (args[0] == "mapping") return Mapping(args, out);
    if (args[0] == "table1") return Table1(args, out, err);
    if (args[0] == "scalability") return Scalability(args, out, err);
    if (args[0] == "sweep") return Sweep(args, out, err);
    if (args[0] == "scenes") return Scenes(args, out, err);
    std::string known = "run, mapping, table1, scalability, sweep, scenes";
    for (const ExtraCommand& c : extra) {
      if (args[0] == c.name) return c.run(args, out, err);
      known += ", " + c.name;
    }
    throw UsageError("unknown command '" + args[0] + "' (known: " + known + ")");
  } catch (const UsageError& e) {
    err << "haul-bench: " << e.what() << "\n(see haul-bench --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "haul-bench: " << e.what() << "\n";
    return kExitRuntime;
  }
}

}  // namespace haul::bench
