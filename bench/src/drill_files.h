#pragma once
// haul-drill: a drill's values and the run's files made from the drill file (drill_spec.cc).
// Internal to haul_drill.

#include <map>
#include <string>
#include <utility>

#include "haul/bench/drill.h"

namespace haul::bench {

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

}  // namespace haul::bench
