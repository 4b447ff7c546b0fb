#pragma once
// haul-drill: failure-injection drills. A drill is a scenario plus an injected fault plus pass
// criteria (tests/drills/*.yaml, format in tests/drills/README.md), run end to end through the
// real processes by RunTeam (launch.h), measured from the simulator's ground truth, its events
// log, the launcher's timeline, what the drill saw on DDS and on the CAN bus, and judged.
//
//   haul-drill --all [--json FILE] [--out DIR] [--bus SPEC]   (DrillMain; --help for the rest)
//
// Loading, measuring and judging are plain functions on plain data, so they are tested without
// running anything; DrillMain runs them.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "launch.h"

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
  std::vector<std::string> sim_events_yaml;  // each event as a YAML flow map, appended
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

// The variables a drill's values may use, from the run's team and scenario files:
// mocap_timeout_s, robot_status_timeout_s, command_expiry_s, goal_hold_s, goal_tolerance_m,
// start_timeout_s, planner_tick_s (1 / planner.control_rate_hz), agent_tick_s, cmd_timeout_s,
// stop_ramp_s, heartbeat_timeout_s (the slowest robot's), watchdog_timeout_s,
// heartbeat_period_s (scenario motors), status_lease_s and command_lease_s (the RobotStatus and
// RobotCommand writers' liveliness leases in the DDS profiles file; absent without one).
std::map<std::string, double> DrillVariables(const std::string& team_file,
                                             const std::string& scenario_file);
// Evaluates `text`; throws std::invalid_argument naming the unknown variable or bad term.
double EvaluateDrillValue(const std::string& text, const std::map<std::string, double>& vars);

// Writes the run's team and scenario files (the bases with the overrides and events applied,
// paths inside them made absolute) into `dir`; returns their paths. Overrides are evaluated
// against the base files' variables. Throws haul::ConfigError naming the drill file and key.
std::pair<std::string, std::string> WriteDrillFiles(const DrillSpec& spec, const std::string& dir);
// Resolves every criterion value against the run's files' variables.
void ResolveCriteria(const std::map<std::string, double>& vars, DrillSpec* spec);

// ---- what a run recorded ---------------------------------------------------------------

// One line of the run's timeline, on the simulator's time (s since it started).
struct DrillEvent {
  double t_s = 0.0;
  std::string source;  // sim | launcher | planner | agent<ID> | drill
  std::string what;
};

struct DrillCommandTick {         // one planner tick's commands, as the drill saw them on DDS
  double t_s = 0.0;               // created_at on the simulator's time
  std::map<uint32_t, bool> stop;  // robot id -> mode is STOP
};

struct DrillSetpoint {  // one Set_Input_Vel seen on the bus
  double t_s = 0.0;
  uint32_t node = 0;
  double vel_rev_s = 0.0;
};

struct AgentCounts {  // the command counts of the last RobotStatus the drill heard
  bool found = false;
  msg::CommandCounts commands;
};

struct RogueCounts {  // haul-drill-rogue's report (--report FILE, JSON)
  bool found = false;
  uint64_t nan = 0, out_of_range = 0, expired = 0;
};

struct DrillRecord {
  TeamConfig team;  // the run's
  std::vector<TruthSample> truth;
  std::vector<DrillEvent> events;  // merged, sorted by time
  std::vector<DrillCommandTick> commands;
  std::vector<DrillSetpoint> setpoints;
  std::vector<double> mocap_t_s;  // arrival of each MocapFrame at the drill
  std::vector<uint32_t> removed;  // robots the scenario removed from under the payload
  std::map<uint32_t, AgentCounts> agent_counts;  // latest instance per robot
  RogueCounts rogue;
  double planner_started_s = std::numeric_limits<double>::quiet_NaN();
  int planner_exit = -1;
  std::vector<ProcessOutcome> processes;
};

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct DrillMeasures {
  double inject_s = kNotMeasured;  // the fault, on the simulator's time
  double from_s = kNotMeasured;    // what the times count from (DrillSpec::from)
  double detect_s = kNotMeasured, safe_s = kNotMeasured, recover_s = kNotMeasured;
  // Every safe test, whichever the drill names (s after from_s).
  double commanded_stop_s = kNotMeasured, setpoints_zero_s = kNotMeasured,
         wheels_stopped_s = kNotMeasured;
  double distance_to_goal_m = kNotMeasured, min_clearance_m = kNotMeasured,
         max_inter_robot_error_m = kNotMeasured;
  bool collision_free = true;
  bool at_rest_at_end = false;
  // watchdog_robot: its axes' watchdog trips and its wheels at rest (s after the fault).
  double watchdog_left_s = kNotMeasured, watchdog_right_s = kNotMeasured,
         watchdog_wheels_at_rest_s = kNotMeasured;
  bool rearmed = false;
  double rearmed_s = kNotMeasured;
  bool rogue_wheels_still = false;
  std::vector<std::string> notes;  // figures worth a line in the report
};

DrillMeasures MeasureDrill(const DrillSpec& spec, const DrillRecord& record);

struct DrillVerdict {
  bool passed = false;
  std::vector<std::string> missed;  // one line per criterion missed, naming it and the figures
};

DrillVerdict JudgeDrill(const DrillSpec& spec, const DrillRecord& record, const DrillMeasures& m);

struct DrillReport {
  std::string drill;
  DrillVerdict verdict;
  DrillMeasures measures;
  std::string out_dir;
  double wall_s = 0.0;  // how long the drill took
};

// The summary table (one line per drill) and the --json list.
std::string DrillTable(const std::vector<DrillReport>& reports);
std::string DrillJson(const std::vector<DrillReport>& reports);

// Which PlanStatus samples are planner events for the drill: a state differing from the last
// one heard from the same planner process (PlanStatus::planner_started_at_ns), and the first
// state of every planner process. A restarted planner whose first status the drill hears says
// "running" (its earlier ones went out while discovery settled) is still a new "running".
class PlanStateChanges {
 public:
  // True when (planner, state) is an event; remembers it.
  bool Take(int64_t planner_started_at_ns, const std::string& state);

 private:
  int64_t planner_started_at_ns_ = 0;
  std::string state_;
};

// Parses haul-agent's "commands: N accepted, ..." summary and haul-drill-rogue's "sent ..."
// line from a log's text (the last such line counts).
// haul-drill-rogue's report: {"robot": R, "nan": N, "out_of_range": M, "expired": K}. Not
// found when the file is missing; throws std::runtime_error naming the file when it is bad.
RogueCounts ReadRogueReport(const std::string& path);

int DrillMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
std::string DrillUsage();

}  // namespace haul::bench
