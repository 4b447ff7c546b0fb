// haul-drill: drill files, their values, and the run's team and scenario files.
#include <dirent.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "drill.h"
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

// A value node: a number as it is written, or a string (an expression or a name).
DrillValue ReadValue(const YamlNode& node) {
  if (!node.IsScalar()) node.Fail("expected a number or an expression, got " + node.Describe());
  return {node.Describe(), kNotMeasured};
}

// "planner:hold", "agent:fault", "agent2:fault", "sim:watchdog_expired", ...
void CheckMarker(const YamlNode& node) {
  const std::string m = node.AsString();
  const size_t colon = m.find(':');
  const std::string source = m.substr(0, colon);
  const bool agent = source.rfind("agent", 0) == 0 &&
                     std::all_of(source.begin() + 5, source.end(),
                                 [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  if (colon == std::string::npos || colon + 1 >= m.size() ||
      !(source == "planner" || source == "sim" || source == "launcher" || agent)) {
    node.Fail("expected a marker planner:STATE, agent[ID]:fault|stale|bad_command, sim:KIND or "
              "launcher:WHAT, got " +
              node.Describe());
  }
}

DrillCriteria ReadCriteria(const YamlNode& c) {
  c.ExpectKeys({"outcome", "max_distance_to_goal_m", "collision_free", "max_inter_robot_error_m",
                "max_detect_s", "max_safe_s", "max_recover_s", "no_crash", "watchdog_stop",
                "rearmed", "rogue"});
  DrillCriteria k;
  if (const auto o = c.OptionalChild("outcome")) {
    const std::string v = o->AsString();
    if (v == "goal") {
      k.outcome = DrillOutcome::kGoal;
    } else if (v == "stopped") {
      k.outcome = DrillOutcome::kStopped;
    } else if (v == "goal_or_stopped") {
      k.outcome = DrillOutcome::kGoalOrStopped;
    } else {
      o->Fail("expected goal, stopped or goal_or_stopped, got " + o->Describe());
    }
  }
  auto value = [&c](const char* key, std::optional<DrillValue>* out) {
    if (const auto n = c.OptionalChild(key)) *out = ReadValue(*n);
  };
  value("max_distance_to_goal_m", &k.max_distance_to_goal_m);
  value("max_inter_robot_error_m", &k.max_inter_robot_error_m);
  value("max_detect_s", &k.max_detect_s);
  value("max_safe_s", &k.max_safe_s);
  value("max_recover_s", &k.max_recover_s);
  if (c.Has("collision_free")) k.collision_free = c.Child("collision_free").AsBool();
  if (c.Has("no_crash")) k.no_crash = c.Child("no_crash").AsBool();
  if (const auto w = c.OptionalChild("watchdog_stop")) {
    w->ExpectKeys({"robot", "max_s"});
    k.watchdog_robot = static_cast<uint32_t>(w->Child("robot").AsBoundedInteger(bounds::kRobotId));
    k.watchdog_max_s = ReadValue(w->Child("max_s"));
  }
  if (const auto r = c.OptionalChild("rearmed")) {
    r->ExpectKeys({"robot"});
    k.rearmed_robot = static_cast<uint32_t>(r->Child("robot").AsBoundedInteger(bounds::kRobotId));
  }
  if (const auto r = c.OptionalChild("rogue")) {
    r->ExpectKeys({"min_counted_fraction", "wheels_still_before_planner"});
    if (const auto f = r->OptionalChild("min_counted_fraction")) {
      k.rogue_min_counted_fraction = ReadValue(*f);
    }
    if (r->Has("wheels_still_before_planner")) {
      k.rogue_wheels_still = r->Child("wheels_still_before_planner").AsBool();
    }
  }
  return k;
}

std::vector<std::pair<std::string, DrillValue>> ReadOverrides(const YamlNode& root,
                                                              const char* key) {
  std::vector<std::pair<std::string, DrillValue>> out;
  const auto node = root.OptionalChild(key);
  if (!node) return out;
  node->ExpectMap();
  // YamlNode has no key iteration: read the keys with yaml-cpp, then each value through YamlNode
  // for its messages.
  const YAML::Node raw = YAML::LoadFile(root.source())[key];
  for (const auto& kv : raw) {
    const std::string k = kv.first.as<std::string>();
    out.emplace_back(k, ReadValue(node->Child(k)));
  }
  return out;
}

void CheckRobot(const YamlNode& node, uint32_t id, const TeamConfig& team) {
  if (team.FindRobot(id) == nullptr) {
    node.Fail("no robot " + std::to_string(id) + " in " + team.source);
  }
}

}  // namespace

DrillSpec LoadDrill(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  root.ExpectKeys({"drill", "description", "team", "scenario", "timeout_s", "team_overrides",
                   "scenario_overrides", "sim_events", "processes", "rogue", "planner_start_s",
                   "measure", "criteria"});
  DrillSpec s;
  s.file = path;
  s.name = root.String("drill");
  s.description = root.StringOr("description", "");
  s.team_file = ResolveRelativeTo(path, root.String("team"));
  s.scenario_file = ResolveRelativeTo(path, root.String("scenario"));
  s.timeout_s = root.BoundedOr("timeout_s", bounds::kDurationS, s.timeout_s);
  s.planner_start_s = root.BoundedOr("planner_start_s", bounds::kEventTimeS, 0.0);
  s.team_overrides = ReadOverrides(root, "team_overrides");
  s.scenario_overrides = ReadOverrides(root, "scenario_overrides");
  if (const auto events = root.OptionalChild("sim_events")) {
    for (const YamlNode& e : events->Elements()) {
      e.ExpectMap();
      e.Bounded("time_s", bounds::kEventTimeS);
      s.sim_event_types.push_back(e.String("type"));
    }
  }
  if (const auto list = root.OptionalChild("processes")) {
    for (const YamlNode& p : list->Elements()) {
      p.ExpectKeys({"time_s", "action", "process"});
      DrillProcessAction a{p.Bounded("time_s", bounds::kEventTimeS), p.String("action"),
                           p.String("process")};
      if (a.action != "kill" && a.action != "restart") {
        p.Child("action").Fail("expected kill or restart, got " + p.Child("action").Describe());
      }
      if (a.process != "haul-planner" && a.process != "haul-mocap-bridge" &&
          a.process.rfind("haul-agent-", 0) != 0) {
        p.Child("process").Fail("expected haul-planner, haul-mocap-bridge or haul-agent-<id>, got " +
                                p.Child("process").Describe());
      }
      s.processes.push_back(a);
    }
  }
  if (const auto r = root.OptionalChild("rogue")) {
    r->ExpectKeys({"robot", "time_s", "duration_s", "rate_hz"});
    DrillRogue rogue;
    rogue.robot = static_cast<uint32_t>(r->Child("robot").AsBoundedInteger(bounds::kRobotId));
    rogue.time_s = r->Bounded("time_s", bounds::kEventTimeS);
    rogue.duration_s = r->Bounded("duration_s", bounds::kDurationS);
    rogue.rate_hz = r->BoundedOr("rate_hz", bounds::kCommandRateHz, rogue.rate_hz);
    if (rogue.rate_hz > 1000) r->Child("rate_hz").Fail("expected at most 1000, got " + r->Child("rate_hz").Describe());
    s.rogue = rogue;
  }
  const YamlNode m = root.Child("measure");
  m.ExpectKeys({"from", "detect", "safe", "safe_robots", "recover", "wheel_at_rest_radps"});
  const std::string from = m.StringOr("from", "fault");
  if (from == "fault") {
    s.from = DrillFrom::kFault;
  } else if (from == "last_mocap_frame") {
    s.from = DrillFrom::kLastMocapFrame;
  } else {
    m.Child("from").Fail("expected fault or last_mocap_frame, got " + m.Child("from").Describe());
  }
  if (m.Has("detect")) {
    CheckMarker(m.Child("detect"));
    s.detect = m.String("detect");
  }
  if (m.Has("recover")) {
    CheckMarker(m.Child("recover"));
    s.recover = m.String("recover");
  }
  if (m.Has("safe")) {
    s.safe = m.String("safe");
    if (s.safe != "commanded_stop" && s.safe != "setpoints_zero" && s.safe != "wheels_stopped") {
      m.Child("safe").Fail("expected commanded_stop, setpoints_zero or wheels_stopped, got " +
                           m.Child("safe").Describe());
    }
  }
  if (const auto robots = m.OptionalChild("safe_robots")) {
    for (const YamlNode& r : robots->Elements()) {
      s.safe_robots.push_back(static_cast<uint32_t>(r.AsBoundedInteger(bounds::kRobotId)));
    }
  }
  if (const auto w = m.OptionalChild("wheel_at_rest_radps")) {
    s.wheel_at_rest_radps = {w->Describe(), w->AsBounded(bounds::kWheelAtRestRadps)};
  }
  s.criteria = ReadCriteria(root.Child("criteria"));
  // Robot ids named by the drill must exist in its (base) team.
  const TeamConfig team = LoadTeamConfig(s.team_file);
  if (s.rogue) CheckRobot(root.Child("rogue").Child("robot"), s.rogue->robot, team);
  if (s.criteria.watchdog_robot) {
    CheckRobot(root.Child("criteria").Child("watchdog_stop").Child("robot"),
               *s.criteria.watchdog_robot, team);
  }
  if (s.criteria.rearmed_robot) {
    CheckRobot(root.Child("criteria").Child("rearmed").Child("robot"), *s.criteria.rearmed_robot,
               team);
  }
  for (size_t i = 0; i < s.safe_robots.size(); ++i) {
    CheckRobot(m.Child("safe_robots").Elements()[i], s.safe_robots[i], team);
  }
  for (size_t i = 0; i < s.processes.size(); ++i) {
    const std::string& p = s.processes[i].process;
    if (p.rfind("haul-agent-", 0) != 0) continue;
    const YamlNode node = root.Child("processes").Elements()[i].Child("process");
    char* end = nullptr;
    const unsigned long id = std::strtoul(p.c_str() + 11, &end, 10);
    if (*end != '\0' || team.FindRobot(static_cast<uint32_t>(id)) == nullptr) {
      node.Fail("no robot for " + node.Describe() + " in " + team.source);
    }
  }
  return s;
}

std::vector<std::string> ListDrillFiles(const std::string& dir) {
  std::vector<std::string> files;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) throw std::runtime_error("cannot read the drill folder '" + dir + "'");
  while (const dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0) {
      files.push_back(dir + "/" + name);
    }
  }
  closedir(d);
  std::sort(files.begin(), files.end());
  return files;
}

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

namespace {

// The liveliness lease of the data_writer profile `profile` in a Fast DDS XML profiles file.
std::optional<double> LeaseOf(const std::string& xml, const std::string& profile) {
  const size_t at = xml.find("profile_name=\"" + profile + "\"");
  if (at == std::string::npos) return std::nullopt;
  const size_t end = xml.find("</data_writer>", at);
  const size_t lease = xml.find("<lease_duration>", at);
  if (lease == std::string::npos || lease > end) return std::nullopt;
  auto field = [&](const char* tag) {
    const std::string open = std::string("<") + tag + ">";
    const size_t p = xml.find(open, lease);
    if (p == std::string::npos || p > end) return 0.0;
    return std::strtod(xml.c_str() + p + open.size(), nullptr);
  };
  return field("sec") + field("nanosec") * 1e-9;
}

}  // namespace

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
    std::ifstream in(team.dds.profiles_file);
    std::stringstream text;
    text << in.rdbuf();
    if (const auto lease = LeaseOf(text.str(), "robot_status_writer")) v["status_lease_s"] = *lease;
    if (const auto lease = LeaseOf(text.str(), "robot_command_writer")) {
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
