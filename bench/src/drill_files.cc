// haul-drill: a drill's values (expressions of the run's variables) and the run's team and
// scenario files made from the drill file (drill_files.h).
#include "drill_files.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "haul/common/dds.h"
#include "haul/common/yaml_config.h"
#include "haul/sim/plant_scenario.h"

namespace haul::bench {
namespace {

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

std::string AbsolutePath(const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  char* resolved = realpath(path.c_str(), nullptr);
  if (resolved == nullptr) return path;
  std::string out = resolved;
  std::free(resolved);
  return out;
}

}  // namespace

// ---- values ----------------------------------------------------------------------------

double EvaluateDrillValue(const std::string& text, const std::map<std::string, double>& vars) {
  // sum := term (('+'|'-') term)*, term := factor ('*' factor)*, factor := number | name
  double total = 0.0;
  double sign = 1.0;
  std::string rest = text;
  bool any = false;
  while (true) {
    size_t cut = std::string::npos;
    for (size_t i = 1; i < rest.size(); ++i) {
      if ((rest[i] == '+' || rest[i] == '-') && rest[i - 1] != 'e' && rest[i - 1] != 'E') {
        cut = i;
        break;
      }
    }
    const std::string term = Trim(rest.substr(0, cut));
    double product = 1.0;
    std::stringstream factors(term);
    bool any_factor = false;
    for (std::string f; std::getline(factors, f, '*');) {
      f = Trim(f);
      if (f.empty()) throw std::invalid_argument("empty term in '" + text + "'");
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (*end == '\0') {
        product *= v;
      } else if (const auto it = vars.find(f); it != vars.end()) {
        product *= it->second;
      } else {
        std::string known;
        for (const auto& [name, unused] : vars) known += (known.empty() ? "" : ", ") + name;
        throw std::invalid_argument("unknown variable '" + f + "' (known: " + known + ")");
      }
      any_factor = true;
    }
    if (!any_factor) throw std::invalid_argument("empty term in '" + text + "'");
    total += sign * product;
    any = true;
    if (cut == std::string::npos) break;
    sign = rest[cut] == '-' ? -1.0 : 1.0;
    rest = rest.substr(cut + 1);
  }
  if (!any || !std::isfinite(total)) throw std::invalid_argument("not a number: '" + text + "'");
  return total;
}


std::map<std::string, double> DrillVariables(const std::string& team_file,
                                             const std::string& scenario_file) {
  const TeamConfig team = LoadTeamConfig(team_file);
  const sim::PlantScenario scenario = sim::LoadPlantScenario(scenario_file, team);
  std::map<std::string, double> v;
  const PlannerSettings& p = team.planner;
  v["mocap_timeout_s"] = p.mocap_timeout_s;
  v["robot_status_timeout_s"] = p.robot_status_timeout_s;
  v["command_expiry_s"] = p.command_expiry_s;
  v["goal_hold_s"] = p.goal_hold_s;
  v["goal_tolerance_m"] = p.goal_tolerance_m;
  v["start_timeout_s"] = p.start_timeout_s;
  v["planner_tick_s"] = 1.0 / p.control_rate_hz;
  double agent_tick = 0, cmd_timeout = 0, stop_ramp = 0, heartbeat_timeout = 0;
  for (const RobotConfig& r : team.robots) {
    agent_tick = std::max(agent_tick, 1.0 / r.agent.control_rate_hz);
    cmd_timeout = std::max(cmd_timeout, r.cmd_timeout_s);
    stop_ramp = std::max(stop_ramp, r.agent.stop_ramp_s);
    heartbeat_timeout = std::max(heartbeat_timeout, r.agent.heartbeat_timeout_s);
  }
  v["agent_tick_s"] = agent_tick;
  v["cmd_timeout_s"] = cmd_timeout;
  v["stop_ramp_s"] = stop_ramp;
  v["heartbeat_timeout_s"] = heartbeat_timeout;
  v["watchdog_timeout_s"] = scenario.motors.watchdog_timeout_s;
  v["heartbeat_period_s"] = scenario.motors.heartbeat_period_s;
  if (!team.dds.profiles_file.empty()) {
    const std::string& xml = team.dds.profiles_file;
    if (const auto lease = dds::WriterLivelinessLeaseS(xml, "robot_status_writer")) {
      v["status_lease_s"] = *lease;
    }
    if (const auto lease = dds::WriterLivelinessLeaseS(xml, "robot_command_writer")) {
      v["command_lease_s"] = *lease;
    }
  }
  return v;
}

namespace {

// Sets `value` at the dotted `path` ("planner.goal_tolerance_m", "robots[*].agent.x") in `node`,
// creating maps on the way.
void SetPath(YAML::Node node, const std::string& path, const YAML::Node& value,
             const std::string& whole) {
  const size_t dot = path.find('.');
  std::string head = path.substr(0, dot);
  const std::string tail = dot == std::string::npos ? "" : path.substr(dot + 1);
  const bool every = head.size() > 3 && head.compare(head.size() - 3, 3, "[*]") == 0;
  if (every) head = head.substr(0, head.size() - 3);
  if (head.empty()) throw std::invalid_argument("bad key path '" + whole + "'");
  if (every) {
    YAML::Node list = node[head];
    if (!list.IsSequence()) throw std::invalid_argument("'" + head + "' is not a list in '" + whole + "'");
    if (tail.empty()) throw std::invalid_argument("'" + whole + "' ends in [*]");
    for (size_t i = 0; i < list.size(); ++i) SetPath(list[i], tail, value, whole);
    return;
  }
  if (tail.empty()) {
    node[head] = value;
    return;
  }
  YAML::Node child = node[head];
  if (!child.IsDefined() || child.IsNull()) {
    node[head] = YAML::Node(YAML::NodeType::Map);
    child = node[head];
  }
  if (!child.IsMap()) throw std::invalid_argument("'" + head + "' is not a map in '" + whole + "'");
  SetPath(child, tail, value, whole);
}

void Apply(const std::vector<std::pair<std::string, DrillValue>>& overrides,
           const std::map<std::string, double>& vars, const std::string& drill_file,
           const char* section, YAML::Node* doc) {
  for (const auto& [key, value] : overrides) {
    YAML::Node v;
    char* end = nullptr;
    const double literal = std::strtod(value.text.c_str(), &end);
    // An expression has an operator or is a variable; anything else is a word or a path.
    const bool expression = value.text.find_first_of("*+") != std::string::npos ||
                            value.text.find(" - ") != std::string::npos ||
                            vars.count(value.text) != 0;
    try {
      if (*end == '\0' && !value.text.empty()) {
        v = literal;
      } else if (key == "dds.profiles_file") {
        v = AbsolutePath(ResolveRelativeTo(drill_file, value.text));
      } else if (!expression) {
        v = value.text;  // "replan"
      } else {
        v = EvaluateDrillValue(value.text, vars);
      }
      SetPath(*doc, key, v, key);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(drill_file + ": " + section + "." + key + ": " + e.what() + ", got " +
                        value.text);
    }
  }
}

void WriteYaml(const YAML::Node& doc, const std::string& path, const std::string& header) {
  YAML::Emitter e;
  e << doc;
  std::ofstream out(path);
  out << header << e.c_str() << "\n";
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace

std::pair<std::string, std::string> WriteDrillFiles(const DrillSpec& spec, const std::string& dir) {
  const std::map<std::string, double> vars = DrillVariables(spec.team_file, spec.scenario_file);
  YAML::Node team = YAML::LoadFile(spec.team_file);
  if (team["dds"] && team["dds"]["profiles_file"]) {
    team["dds"]["profiles_file"] = AbsolutePath(
        ResolveRelativeTo(spec.team_file, team["dds"]["profiles_file"].as<std::string>()));
  }
  YAML::Node scenario = YAML::LoadFile(spec.scenario_file);
  Apply(spec.scenario_overrides, vars, spec.file, "scenario_overrides", &scenario);
  const std::string scenario_path = dir + "/scenario.yaml";
  // The team's overrides see the scenario's (heartbeat_timeout_s: 6 * heartbeat_period_s).
  WriteYaml(scenario, scenario_path, "");
  std::map<std::string, double> team_vars = vars;
  try {
    team_vars = DrillVariables(spec.team_file, scenario_path);
  } catch (const ConfigError& e) {
    throw ConfigError(spec.file + ": the run's files are invalid: " + e.what());
  }
  Apply(spec.team_overrides, team_vars, spec.file, "team_overrides", &team);
  const YAML::Node drill = YAML::LoadFile(spec.file);
  if (drill["sim_events"]) {
    if (!scenario["events"] || scenario["events"].IsNull()) {
      scenario["events"] = YAML::Node(YAML::NodeType::Sequence);
    }
    for (const YAML::Node& e : drill["sim_events"]) scenario["events"].push_back(e);
  }
  const std::string header = "# Written by haul-drill for " + spec.file + " from " +
                             spec.team_file + " and " + spec.scenario_file + "\n";
  const std::string team_path = dir + "/team.yaml";
  WriteYaml(team, team_path, header);
  WriteYaml(scenario, scenario_path, header);
  // Checked as the processes will read them, so a bad override or event names the drill file.
  try {
    const TeamConfig t = LoadTeamConfig(team_path);
    sim::LoadPlantScenario(scenario_path, t);
  } catch (const ConfigError& e) {
    throw ConfigError(spec.file + ": the run's files are invalid: " + e.what());
  }
  return {team_path, scenario_path};
}

void ResolveCriteria(const std::map<std::string, double>& vars, DrillSpec* spec) {
  auto resolve = [&](const char* key, std::optional<DrillValue>* v) {
    if (!v->has_value()) return;
    try {
      (*v)->value = EvaluateDrillValue((*v)->text, vars);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(spec->file + ": criteria." + key + ": " + e.what() + ", got " +
                        (*v)->text);
    }
  };
  DrillCriteria& c = spec->criteria;
  resolve("max_distance_to_goal_m", &c.max_distance_to_goal_m);
  resolve("max_inter_robot_error_m", &c.max_inter_robot_error_m);
  resolve("max_detect_s", &c.max_detect_s);
  resolve("max_safe_s", &c.max_safe_s);
  resolve("max_recover_s", &c.max_recover_s);
  resolve("watchdog_stop.max_s", &c.watchdog_max_s);
  resolve("rogue.min_counted_fraction", &c.rogue_min_counted_fraction);
}

}  // namespace haul::bench
