#pragma once
// haul-drill: failure-injection drills. A drill is a scenario plus an injected fault plus pass
// criteria (tests/drills/*.yaml, format in tests/drills/README.md), run end to end through the
// real processes by RunTeam (haul/bench/launch.h), measured from the simulator's ground truth,
// its events log, the launcher's timeline, what the drill saw on DDS and on the CAN bus, and
// judged.
//
//   haul-drill --all [--json FILE] [--out DIR] [--bus SPEC]   (DrillMain; --help for the rest)
//
// This header holds the drill file (DrillSpec, LoadDrill, its schema) and the command line.
// Loading, measuring and judging are plain functions on plain data, so they are tested without
// running anything; DrillMain runs them.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "haul/common/schema.h"

namespace haul::bench {

// A number in a drill file: a literal, or a sum of terms (each a number, a variable, or
// NUMBER * VARIABLE) over the run's configuration ("mocap_timeout_s + planner_tick_s"); the
// variables are listed by DrillVariables. The text is kept for messages.
struct DrillValue {
  std::string text;
  double value = std::numeric_limits<double>::quiet_NaN();  // after Resolve
};

struct DrillProcessAction {
  double time_s = 0.0;  // since haul-sim started
  std::string action;   // kill | restart
  std::string process;  // haul-planner | haul-agent-<id> | haul-mocap-bridge
};

struct DrillRogue {
  uint32_t robot = 0;
  double time_s = 0.0;
  double duration_s = 1.0;
  double rate_hz = 30.0;
};

// Where the measured times (detect, safe, recover) count from.
enum class DrillFrom {
  kFault,           // the injected fault, as applied (events log / launcher timeline)
  kLastMocapFrame,  // the last mocap frame that reached the drill before the fault's silence
};

enum class DrillOutcome { kGoal, kStopped, kGoalOrStopped };

struct DrillCriteria {
  std::optional<DrillOutcome> outcome;
  std::optional<DrillValue> max_distance_to_goal_m;  // from the truth's last sample
  std::optional<bool> collision_free;
  std::optional<DrillValue> max_inter_robot_error_m;  // robots still carrying the payload
  std::optional<DrillValue> max_detect_s, max_safe_s, max_recover_s;
  std::optional<bool> no_crash;  // no process crashed (the schedule's kills excepted)
  // The named robot's wheels are stopped by its controllers' own watchdog: both axes log
  // watchdog_expired after the fault, and its wheels are at rest within max_s of it.
  std::optional<uint32_t> watchdog_robot;
  std::optional<DrillValue> watchdog_max_s;
  // The named robot's axes are back in closed-loop control after its agent's restart.
  std::optional<uint32_t> rearmed_robot;
  // The rogue's robot's agent counted at least this share of what the rogue sent, per kind.
  std::optional<DrillValue> rogue_min_counted_fraction;
  // The rogue's robot did not move a wheel (truth, and no non-zero setpoint on the bus) while
  // the rogue alone spoke to it (before haul-planner started).
  std::optional<bool> rogue_wheels_still;
};

struct DrillSpec {
  std::string file;  // the drill file, as given
  std::string name;
  std::string description;
  std::string team_file, scenario_file;  // resolved against the drill file (or overridden)
  double timeout_s = 120.0;
  // Dotted keys into the team / scenario file ("planner.on_robot_loss",
  // "robots[*].agent.heartbeat_timeout_s") and their values: numbers, expressions or strings.
  std::vector<std::pair<std::string, DrillValue>> team_overrides, scenario_overrides;
  std::vector<std::string> sim_event_types;  // their types, to find them in the events log
  std::vector<DrillProcessAction> processes;
  std::optional<DrillRogue> rogue;
  double planner_start_s = 0.0;
  DrillFrom from = DrillFrom::kFault;
  std::string detect, recover;  // markers (tests/drills/README.md): "planner:hold", "agent:fault"
  std::string safe;             // commanded_stop | setpoints_zero | wheels_stopped
  std::vector<uint32_t> safe_robots;  // whose wheels the safe test looks at; empty: every robot
  DrillValue wheel_at_rest_radps{"0.05", 0.05};
  DrillCriteria criteria;
};

// Throws haul::ConfigError "<file>: <key>: <what>, got <value>" for a bad drill file.
DrillSpec LoadDrill(const std::string& path);
// The drill file's schema as documentation rows.
std::vector<FieldDoc> DrillFields();
// The drill files of a folder (*.yaml), sorted by name.
std::vector<std::string> ListDrillFiles(const std::string& dir);

// haul-drill's command line: `args` excludes the program name; progress, the table and the
// report folder go to `out`, errors to `err`. Returns 0 when every drill passed, 1 when one
// failed, 2 for bad arguments or a bad drill file.
int DrillMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
std::string DrillUsage();

}  // namespace haul::bench
