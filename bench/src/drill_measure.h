#pragma once
// haul-drill: what a run recorded, how it is measured (drill_measure.cc) and judged, and the
// report (drill_judge.cc). Internal to haul_drill.

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "haul/bench/drill.h"
#include "haul/bench/launch.h"
#include "haul/common/team_config.h"
#include "haul/idl/messages.h"

namespace haul::bench {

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

// haul-drill-rogue's report: {"robot": R, "nan": N, "out_of_range": M, "expired": K}. Not
// found when the file is missing; throws std::runtime_error naming the file when it is bad.
RogueCounts ReadRogueReport(const std::string& path);

// What measuring (drill_measure.cc) and judging (drill_judge.cc) both use.
namespace internal {

inline bool Measured(double v) { return std::isfinite(v); }
// `v` with `digits` decimals; "-" when not measured.
std::string Fixed(double v, int digits);
// The command counts of the rogue's robot's agent (not found: none heard).
AgentCounts RogueAgentCounts(const DrillSpec& spec, const DrillRecord& r);

}  // namespace internal

}  // namespace haul::bench
