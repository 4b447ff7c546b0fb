// haul-drill: drill files (their schema, LoadDrill, ListDrillFiles). Their values and the
// run's files are drill_files.cc.
#include <dirent.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "drill_files.h"
#include "haul/bench/drill.h"
#include "haul/common/flags.h"
#include "haul/common/schema.h"
#include "haul/common/yaml_config.h"
#include "haul/sim/plant_scenario.h"

namespace haul::bench {
namespace {

// A value node: a number as it is written, or a string (an expression or a name).
DrillValue ReadValue(const YamlNode& node) {
  if (!node.IsScalar()) node.Fail("expected a number or an expression, got " + node.Describe());
  return DrillValue{node.Describe()};  // its value: after ResolveCriteria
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

// A map of key paths to values, in the file's order.
std::vector<std::pair<std::string, DrillValue>> ReadOverrides(const YamlNode& node) {
  std::vector<std::pair<std::string, DrillValue>> out;
  for (const std::string& k : node.Keys()) out.emplace_back(k, ReadValue(node.Child(k)));
  return out;
}

constexpr NamedValue<DrillOutcome> kOutcomeNames[] = {{DrillOutcome::kGoal, "goal"},
                                                      {DrillOutcome::kStopped, "stopped"},
                                                      {DrillOutcome::kGoalOrStopped,
                                                       "goal_or_stopped"}};
constexpr NamedValue<DrillFrom> kFromNames[] = {{DrillFrom::kFault, "fault"},
                                                {DrillFrom::kLastMocapFrame, "last_mocap_frame"}};

using Criteria = DrillCriteria;

// An optional DrillValue member: a number as written, or an expression of the drill variables.
Schema<Criteria>::Reader ValueInto(std::optional<DrillValue> Criteria::*m) {
  return [m](const YamlNode& n, Criteria* c) { c->*m = ReadValue(n); };
}
Schema<Criteria>::Reader BoolInto(std::optional<bool> Criteria::*m) {
  return [m](const YamlNode& n, Criteria* c) { c->*m = n.AsBool(); };
}

void ReadOutcome(const YamlNode& n, Criteria* c) {
  DrillOutcome o{};
  if (!FindValue(kOutcomeNames, n.AsString(), &o)) {
    n.Fail("expected one of " + KnownNames(kOutcomeNames) + ", got " + n.Describe());
  }
  c->outcome = o;
}

void ReadWatchdogStop(const YamlNode& n, Criteria* c) {
  n.ExpectKeys({"robot", "max_s"});
  c->watchdog_robot = static_cast<uint32_t>(n.Child("robot").AsBoundedInteger(bounds::kRobotId));
  c->watchdog_max_s = ReadValue(n.Child("max_s"));
}

void ReadRearmed(const YamlNode& n, Criteria* c) {
  n.ExpectKeys({"robot"});
  c->rearmed_robot = static_cast<uint32_t>(n.Child("robot").AsBoundedInteger(bounds::kRobotId));
}

void ReadRogueCriteria(const YamlNode& n, Criteria* c) {
  n.ExpectKeys({"min_counted_fraction", "wheels_still_before_planner"});
  if (const auto f = n.OptionalChild("min_counted_fraction")) {
    c->rogue_min_counted_fraction = ReadValue(*f);
  }
  if (n.Has("wheels_still_before_planner")) {
    c->rogue_wheels_still = n.Child("wheels_still_before_planner").AsBool();
  }
}

Schema<Criteria> CriteriaSchema() {
  using C = Criteria;
  const char* kValue = "number or expression";
  Schema<C> s;
  s.Custom("outcome", ReadOutcome, "one of", KnownNames(kOutcomeNames), "", "goal (planner exit 0), stopped (exit 3 with every wheel at rest at the end) or "
              "goal_or_stopped")
      .Custom("max_distance_to_goal_m", ValueInto(&C::max_distance_to_goal_m), kValue, "m", "",
              "from the truth's last sample")
      .Custom("collision_free", BoolInto(&C::collision_free), "bool", "true, false", "",
              "no obstacle entered (truth)")
      .Custom("max_inter_robot_error_m", ValueInto(&C::max_inter_robot_error_m), kValue, "m", "",
              "robots still carrying the payload")
      .Custom("max_detect_s", ValueInto(&C::max_detect_s), kValue, "s", "", "fault to detect")
      .Custom("max_safe_s", ValueInto(&C::max_safe_s), kValue, "s", "", "fault to safe state")
      .Custom("max_recover_s", ValueInto(&C::max_recover_s), kValue, "s", "", "fault to recovery")
      .Custom("no_crash", BoolInto(&C::no_crash), "bool", "true, false", "",
              "no process crashed (the schedule's kills excepted)")
      .Custom("watchdog_stop", ReadWatchdogStop, "section", "{robot, max_s}", "",
              "the robot's wheels stopped by its controllers' own watchdog within max_s")
      .Custom("rearmed", ReadRearmed, "section", "{robot}", "",
              "the restarted agent re-armed both of the robot's axes")
      .Custom("rogue", ReadRogueCriteria, "section",
              "{min_counted_fraction, wheels_still_before_planner}", "",
              "the agent counted at least min_counted_fraction of each kind of rogue command; "
              "the robot's wheels did not move while the rogue alone spoke to it");
  return s;
}

void ReadSimEvents(const YamlNode& n, DrillSpec* s) {
  for (const YamlNode& e : n.Elements()) {
    e.ExpectMap();
    e.Bounded("time_s", bounds::kEventTimeS);
    s->sim_event_types.push_back(e.String("type"));
  }
}

std::string CheckAction(const std::string& a) {
  return a == "kill" || a == "restart" ? "" : "kill or restart";
}

std::string CheckProcess(const std::string& p) {
  return p == "haul-planner" || p == "haul-mocap-bridge" || p.rfind("haul-agent-", 0) == 0
             ? ""
             : "haul-planner, haul-mocap-bridge or haul-agent-<id>";
}

Schema<DrillProcessAction> ProcessSchema() {
  using P = DrillProcessAction;
  Schema<P> s;
  s.Number("time_s", &P::time_s, bounds::kEventTimeS, "since haul-sim started", Need::kRequired)
      .Custom("action", CheckedText<P>(&P::action, CheckAction), "one of", "kill, restart", "",
              "SIGKILL the process's group, or start it again with the same arguments and log "
              "(as systemd's Restart=)", Need::kRequired)
      .Custom("process", CheckedText<P>(&P::process, CheckProcess), "text",
              "haul-planner, haul-mocap-bridge, haul-agent-<id>", "", "the process",
              Need::kRequired);
  return s;
}

void ReadRogueRate(const YamlNode& n, DrillRogue* r) {
  r->rate_hz = n.AsBounded(bounds::kCommandRateHz);
  if (r->rate_hz > 1000) n.Fail("expected at most 1000, got " + n.Describe());
}

Schema<DrillRogue> RogueSchema() {
  using R = DrillRogue;
  Schema<R> s;
  s.Integer("robot", &R::robot, bounds::kRobotId, "the robot it writes to", Need::kRequired)
      .Number("time_s", &R::time_s, bounds::kEventTimeS, "when it starts", Need::kRequired)
      .Number("duration_s", &R::duration_s, bounds::kDurationS, "how long", Need::kRequired)
      .Custom("rate_hz", ReadRogueRate, "number", "0.1..1000 Hz", "30", "commands per second");
  return s;
}

void ReadDetect(const YamlNode& n, DrillSpec* s) {
  CheckMarker(n);
  s->detect = n.AsString();
}

void ReadRecover(const YamlNode& n, DrillSpec* s) {
  CheckMarker(n);
  s->recover = n.AsString();
}

std::string CheckSafe(const std::string& v) {
  return v == "commanded_stop" || v == "setpoints_zero" || v == "wheels_stopped"
             ? ""
             : "commanded_stop, setpoints_zero or wheels_stopped";
}

void ReadSafeRobots(const YamlNode& n, DrillSpec* s) {
  for (const YamlNode& r : n.Elements()) {
    s->safe_robots.push_back(static_cast<uint32_t>(r.AsBoundedInteger(bounds::kRobotId)));
  }
}

void ReadWheelAtRest(const YamlNode& n, DrillSpec* s) {
  s->wheel_at_rest_radps = {n.Describe(), n.AsBounded(bounds::kWheelAtRestRadps)};
}

Schema<DrillSpec> MeasureSchema() {
  using D = DrillSpec;
  Schema<D> s;
  s.Enum("from", &D::from, kFromNames, "fault: the injected fault as applied (events log or the launcher's timeline); "
         "last_mocap_frame: the last frame that reached the drill before the silence")
      .Custom("detect", ReadDetect, "marker", "planner:STATE, agent[ID]:..., sim:KIND", "",
              "planner:<state> (PlanStatus entered it), agent:<flag> or agent<id>:<flag> "
              "(RobotStatus raised fault, stale, bad_command; back after a silence), "
              "sim:<events-log text>, launcher:<timeline text>: the first at or after from")
      .Custom("safe", CheckedText<D>(&D::safe, CheckSafe), "one of",
              "commanded_stop, setpoints_zero, wheels_stopped", "", "commanded_stop: the first planner tick whose commands are STOP for every robot "
              "still commanded; setpoints_zero: every Set_Input_Vel on the bus is 0; "
              "wheels_stopped: truth, every wheel below wheel_at_rest_radps")
      .Custom("safe_robots", ReadSafeRobots, "list", "robot ids", "every robot",
              "whose setpoints and wheels the safe tests look at")
      .Custom("recover", ReadRecover, "marker", "as detect", "", "a marker as detect, the first after detect")
      .Custom("wheel_at_rest_radps", ReadWheelAtRest, "number",
              DescribeBound(bounds::kWheelAtRestRadps), "0.05",
              "a wheel slower than this is still");
  return s;
}

// A file named relative to the drill file.
Schema<DrillSpec>::Reader FileInto(std::string DrillSpec::*m, const std::string& path) {
  return [m, path](const YamlNode& n, DrillSpec* d) {
    d->*m = ResolveRelativeTo(path, n.AsString());
  };
}

Schema<DrillSpec>::Reader OverridesInto(
    std::vector<std::pair<std::string, DrillValue>> DrillSpec::*m) {
  return [m](const YamlNode& n, DrillSpec* d) { d->*m = ReadOverrides(n); };
}

void DrillFields(Schema<DrillSpec>* s, const std::string& path) {
  using D = DrillSpec;
  s->Text("drill", &D::name, "name (the report folder)", Need::kRequired)
      .Text("description", &D::description, "one line")
      .Custom("team", FileInto(&D::team_file, path), "file", "relative to the drill file", "",
              "the base team file (--team replaces it for every drill)", Need::kRequired)
      .Custom("scenario", FileInto(&D::scenario_file, path), "file", "relative to the drill file",
              "", "the base plant scenario (--scenario replaces it)", Need::kRequired)
      .Number("timeout_s", &D::timeout_s, bounds::kDurationS, "the run's limit (haul-launch --timeout-s)")
      .Custom("team_overrides", OverridesInto(&D::team_overrides), "map",
              "dotted.key: value", "",
              "set in the run's copy of the team file; robots[*].key sets it for every robot; a "
              "value is a number, a word or an expression of the variables, evaluated on the base "
              "files (a team override also sees the scenario overrides)")
      .Custom("scenario_overrides", OverridesInto(&D::scenario_overrides), "map",
              "dotted.key: value", "",
              "set in the run's copy of the scenario, as team_overrides")
      .Custom("sim_events", ReadSimEvents, "list", "plant scenario events", "",
              "haul-sim events appended to the scenario's (sim/scenarios/README.md)")
      .List("processes", &D::processes, ProcessSchema(), "process kills and restarts")
      .Nested<DrillRogue>("rogue", RogueSchema(), [](DrillRogue r, D* d) { d->rogue = r; },
                          "start haul-drill-rogue, a rogue RobotCommand writer")
      .Number("planner_start_s", &D::planner_start_s, bounds::kEventTimeS,
              "start haul-planner this long after haul-sim (0: with the others)")
      .Section("measure", [](D& d) -> D& { return d; }, MeasureSchema(), "what is timed: detect, safe and recover, from the fault",
               Need::kRequired)
      .Section("criteria", &D::criteria, CriteriaSchema(), "what passes", Need::kRequired);
}

Schema<DrillSpec> DrillSchema(const std::string& path) {
  Schema<DrillSpec> s;
  DrillFields(&s, path);
  return s;
}

void CheckRobot(const YamlNode& node, uint32_t id, const TeamConfig& team) {
  if (team.FindRobot(id) == nullptr) {
    node.Fail("no robot " + std::to_string(id) + " in " + team.source);
  }
}

void CheckAgentProcesses(const YamlNode& root, const DrillSpec& s, const TeamConfig& team) {
  for (size_t i = 0; i < s.processes.size(); ++i) {
    const std::string& p = s.processes[i].process;
    if (p.rfind("haul-agent-", 0) != 0) continue;
    const YamlNode node = root.Child("processes").Elements()[i].Child("process");
    long long id = 0;
    std::string error;
    if (!ParseWhole(p.substr(11), bounds::kRobotId, &id, &error) ||
        team.FindRobot(static_cast<uint32_t>(id)) == nullptr) {
      node.Fail("no robot for " + node.Describe() + " in " + team.source);
    }
  }
}

// Robot ids named by the drill must exist in its (base) team.
void CheckRobots(const YamlNode& root, const DrillSpec& s) {
  const TeamConfig team = LoadTeamConfig(s.team_file);
  const YamlNode criteria = root.Child("criteria");
  if (s.rogue) CheckRobot(root.Child("rogue").Child("robot"), s.rogue->robot, team);
  if (s.criteria.watchdog_robot) {
    CheckRobot(criteria.Child("watchdog_stop").Child("robot"), *s.criteria.watchdog_robot, team);
  }
  if (s.criteria.rearmed_robot) {
    CheckRobot(criteria.Child("rearmed").Child("robot"), *s.criteria.rearmed_robot, team);
  }
  for (size_t i = 0; i < s.safe_robots.size(); ++i) {
    CheckRobot(root.Child("measure").Child("safe_robots").Elements()[i], s.safe_robots[i], team);
  }
  CheckAgentProcesses(root, s, team);
}

}  // namespace

DrillSpec LoadDrill(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  DrillSpec s;
  DrillSchema(path).ReadInto(root, &s);
  s.file = path;
  CheckRobots(root, s);
  return s;
}

std::vector<FieldDoc> DrillFields() { return DrillSchema("").Document(); }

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

}  // namespace haul::bench
