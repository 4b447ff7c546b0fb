#include "cli.h"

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
#include "sweep.h"

namespace haul::bench {
namespace {

sim::Scenario ScenarioFromFlags(const ParsedFlags& flags) {
  const auto file = flags.values.find("--scenario");
  if (file == flags.values.end()) throw UsageError("run needs --scenario FILE");
  sim::Scenario scenario;
  try {
    scenario = sim::LoadScenario(file->second);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  scenario.task.steps = ParseCount(flags, "--steps", scenario.task.steps);
  const std::string steps_error = BoundError(scenario.task.steps, bounds::kSteps);
  if (!steps_error.empty()) throw UsageError("--steps: " + steps_error);
  if (const auto loop = flags.values.find("--loop"); loop != flags.values.end()) {
    try {
      scenario.loop.mode = sim::LoopModeFromName(loop->second);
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
  const ParsedFlags flags = ParseFlags(
      args, 1, {"--scenario", "--method", "--json", "--steps", "--loop", "--repeat"}, {"--quiet"});
  const sim::Scenario scenario = ScenarioFromFlags(flags);
  const auto method_it = flags.values.find("--method");
  const std::string method = method_it == flags.values.end() ? "fg" : method_it->second;
  std::unique_ptr<planner::Planner> planner;
  try {
    planner = planner::MakePlanner(method, scenario.planner);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--method: ") + e.what());
  }
  const bool quiet = flags.switches.count("--quiet") != 0;
  const sim::ProgressFn progress = [&](int replans, const Pose2& X) {
    if (!quiet && replans % 10 == 0) {
      err << "  re-plan " << replans << ": centroid (" << X.x_m << ", " << X.y_m << ")\n";
    }
  };
  // Repeats run the same mission again in the same process (warm caches, like a planner that
  // has been running); the report is the last run's, plus every run's solver total.
  const int repeats = ParseCount(flags, "--repeat", 1);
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
  if (const auto json = flags.values.find("--json"); json != flags.values.end()) {
    WriteTextFile("--json", json->second, MetricsJson(report));
  }
  return kExitOk;
}

// Times the per-robot mapping of one rotation and one translation phase, plus the wheel speeds
// and the team saturation, for a ring of robots.
int Mapping(const std::vector<std::string>& args, std::ostream& out) {
  const ParsedFlags flags = ParseFlags(args, 1, {"--robots", "--repeats"}, {});
  const int robots = ParseCount(flags, "--robots", 128);
  const int repeats = ParseCount(flags, "--repeats", 20000);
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

std::string UsageText() {
  return R"(usage: haul-bench COMMAND [FLAGS]

Commands:
  run       run one offline mission and print its metrics
  mapping   time the per-robot mapping (ns per robot)
  table1    the paper's Table I: Experiment 1 with fg and the four MPC variants, interleaved
  scalability  the paper's Fig. 4: time against robots and against obstacles (tables, SVG)
  sweep     exhaustive parameter search over a YAML grid, best set per method

run flags:
  --scenario FILE   scenario YAML (required; format in bench/scenarios/README.md)
  --method NAME     planning method: fg (default), mpc-c-g, mpc-c-gf, mpc-p-g, mpc-p-gf
  --json OUT        also write the metrics as one JSON object to OUT
  --steps N         override the scenario's number of steps N (whole number >= 1)
  --loop MODE       override the loop: step (the paper's) or continuous
  --repeat K        run the mission K times in-process (warm caches); report the last run
                    and every run's solver total (default 1: one cold run)
  --quiet           no progress on stderr

table1 flags:
  --scenario FILE   default bench/scenarios/exp1_table1.yaml (the paper's straight reference)
  --repeat K        interleaved runs per method (default 5); times are medians
  --json OUT        a list of objects with the run --json keys, one per method
  --quiet           no progress on stderr

scalability flags:
  --scenario FILE   default bench/scenarios/exp1_table1.yaml
  --robots LIST     robot counts (default 4,8,16,32,64,128; five obstacles)
  --obstacles LIST  obstacle counts in 1..7 (default 1,...,7; the five paper obstacles in
                    order, then (6, -0.4) and (1.5, 0.35); four robots)
  --methods LIST    default fg,mpc-c-g,mpc-p-g (fg first: percentages are relative to it)
  --repeat K        interleaved runs per cell (default 5); times are medians
  --json OUT        one object per cell and method
  --svg-dir DIR     write fig4_time_vs_robots.svg and fig4_time_vs_obstacles.svg there
  --quiet           no progress on stderr

sweep flags:
  --grid FILE       the grid (format in bench/src/sweep.h and bench/scenarios/README.md)
  --json OUT        best set per method as JSON
  --quiet           no progress on stderr

mapping flags:
  --robots N        team size (default 128)
  --repeats K       repetitions to time (default 20000)

  --help, -h        this text

Exit codes: 0 success, 1 run-time failure, 2 usage error (unknown flag, bad value, bad file).
)";
}

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    err << "haul-bench: missing command\n" << UsageText();
    return kExitUsage;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    out << UsageText();
    return kExitOk;
  }
  try {
    for (const std::string& a : args) {
      if (a == "--help" || a == "-h") {
        out << UsageText();
        return kExitOk;
      }
    }
    if (args[0] == "run") return Run(args, out, err);
    if (args[0] == "mapping") return Mapping(args, out);
    if (args[0] == "table1") return Table1(args, out, err);
    if (args[0] == "scalability") return Scalability(args, out, err);
    if (args[0] == "sweep") return Sweep(args, out, err);
    throw UsageError("unknown command '" + args[0] +
                     "' (known: run, mapping, table1, scalability, sweep)");
  } catch (const UsageError& e) {
    err << "haul-bench: " << e.what() << "\n(see haul-bench --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "haul-bench: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace haul::bench
