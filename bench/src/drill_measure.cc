// haul-drill: measuring a recorded run, judging it against the drill's criteria, and reporting.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <unistd.h>

#include "drill.h"
#include "haul/common/yaml_config.h"
#include "json_writer.h"

namespace haul::bench {
namespace {

bool Measured(double v) { return std::isfinite(v); }

// Before anything on the simulator's time (the launcher starts processes before its time 0).
constexpr double kBeforeAll = -1e9;

std::string Fixed(double v, int digits) {
  if (!Measured(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

std::string Seconds(double v) { return Measured(v) ? Fixed(v, 3) + " s" : "not measured"; }

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The first event at or after `after_s` that the marker names (drill.h, DrillSpec::detect).
double FindMarker(const std::vector<DrillEvent>& events, const std::string& marker,
                  double after_s) {
  if (marker.empty() || !Measured(after_s)) return kNotMeasured;
  const size_t colon = marker.find(':');
  const std::string source = marker.substr(0, colon);
  const std::string what = marker.substr(colon + 1);
  for (const DrillEvent& e : events) {
    if (e.t_s < after_s) continue;
    const bool source_ok = source == "agent" ? StartsWith(e.source, "agent") : e.source == source;
    if (!source_ok) continue;
    const bool what_ok = source == "planner" || StartsWith(source, "agent")
                             ? e.what == what
                             : StartsWith(e.what, what);
    if (what_ok) return e.t_s;
  }
  return kNotMeasured;
}

const RobotConfig* RobotOf(const TeamConfig& team, uint32_t id) { return team.FindRobot(id); }

std::vector<size_t> RobotIndices(const TeamConfig& team, const std::vector<uint32_t>& ids) {
  std::vector<size_t> out;
  for (size_t i = 0; i < team.robots.size(); ++i) {
    if (ids.empty() || std::find(ids.begin(), ids.end(), team.robots[i].id) != ids.end()) {
      out.push_back(i);
    }
  }
  return out;
}

bool AtRest(const TruthSample& s, const std::vector<size_t>& robots, double at_rest) {
  if (s.wheels_radps.empty()) return false;
  for (size_t i : robots) {
    if (std::abs(s.wheels_radps[i].first) > at_rest ||
        std::abs(s.wheels_radps[i].second) > at_rest) {
      return false;
    }
  }
  return true;
}

// The injected fault's time: the earliest of the drill's sim events (as the events log shows
// them applied), its process actions and the rogue's start (as the launcher's timeline shows).
double InjectTime(const DrillSpec& spec, const DrillRecord& r) {
  double t = kNotMeasured;
  auto take = [&t](double v) {
    if (Measured(v) && (!Measured(t) || v < t)) t = v;
  };
  for (const std::string& type : spec.sim_event_types) {
    take(FindMarker(r.events, "sim:event " + type, kBeforeAll));
    take(FindMarker(r.events, "sim:" + type + " ", kBeforeAll));  // controller_silent's own line
  }
  for (const DrillProcessAction& a : spec.processes) {
    take(FindMarker(r.events, "launcher:" + a.action + " " + a.process, kBeforeAll));
  }
  if (spec.rogue) take(FindMarker(r.events, "launcher:start haul-drill-rogue", kBeforeAll));
  return t;
}

// The last mocap frame before the silence that starts at (or just after) `inject_s`.
double LastFrameBefore(const std::vector<double>& arrivals, double inject_s) {
  for (size_t k = 0; k + 1 < arrivals.size(); ++k) {
    if (arrivals[k] < inject_s - 0.05) continue;
    if (arrivals[k + 1] - arrivals[k] > 0.1) return arrivals[k];
  }
  return kNotMeasured;
}

// The first time at or after `from_s` from which the state holds at every observation before
// `until_s` (the recovery, or the end): a safe state entered and kept, not a passing moment
// (a pivoting team has ticks that are all STOP, wheels at zero between moves).
double HoldsFrom(const std::vector<std::pair<double, bool>>& states, double from_s,
                 double until_s) {
  double since = kNotMeasured;
  for (const auto& [t, ok] : states) {
    if (t >= until_s) break;
    if (!ok) {
      since = kNotMeasured;
    } else if (t >= from_s && !Measured(since)) {
      since = t;
    }
  }
  return since;
}

// Per planner tick: STOP for every robot that is still being commanded (any command within
// 0.2 s after it); robots the planner dropped do not count.
std::vector<std::pair<double, bool>> StopTicks(const std::vector<DrillCommandTick>& ticks) {
  std::vector<std::pair<double, bool>> out;
  std::map<uint32_t, bool> latest;
  for (size_t k = 0; k < ticks.size(); ++k) {
    for (const auto& [id, stop] : ticks[k].stop) latest[id] = stop;
    bool all = !ticks[k].stop.empty();
    for (size_t j = k; j < ticks.size() && all && ticks[j].t_s <= ticks[k].t_s + 0.2; ++j) {
      for (const auto& [id, unused] : ticks[j].stop) {
        const auto it = latest.find(id);
        if (it == latest.end() || !it->second) all = false;
      }
    }
    out.emplace_back(ticks[k].t_s, all);
  }
  return out;
}

// Per Set_Input_Vel heard: the latest setpoint of every node is 0.
std::vector<std::pair<double, bool>> ZeroSetpoints(const std::vector<DrillSetpoint>& setpoints,
                                                   const std::vector<uint32_t>& nodes) {
  std::vector<std::pair<double, bool>> out;
  std::map<uint32_t, double> latest;
  for (const DrillSetpoint& p : setpoints) {
    latest[p.node] = p.vel_rev_s;
    bool all = true;
    for (uint32_t n : nodes) {
      const auto it = latest.find(n);
      if (it == latest.end() || it->second != 0.0) all = false;
    }
    out.emplace_back(p.t_s, all);
  }
  return out;
}

}  // namespace

bool PlanStateChanges::Take(int64_t planner_started_at_ns, const std::string& state) {
  if (planner_started_at_ns == planner_started_at_ns_ && state == state_) return false;
  planner_started_at_ns_ = planner_started_at_ns;
  state_ = state;
  return true;
}

DrillMeasures MeasureDrill(const DrillSpec& spec, const DrillRecord& r) {
  DrillMeasures m;
  m.inject_s = InjectTime(spec, r);
  m.from_s = m.inject_s;
  if (spec.from == DrillFrom::kLastMocapFrame && Measured(m.inject_s)) {
    m.from_s = LastFrameBefore(r.mocap_t_s, m.inject_s);
    if (Measured(m.from_s)) {
      m.notes.push_back("last mocap frame before the silence arrived " +
                        Fixed(m.from_s - m.inject_s, 3) + " s after the fault's start");
    }
  }
  const double detect_t = FindMarker(r.events, spec.detect, m.from_s);
  m.detect_s = detect_t - m.from_s;
  const std::vector<size_t> safe_robots = RobotIndices(r.team, spec.safe_robots);
  std::vector<uint32_t> nodes;
  for (size_t i : safe_robots) {
    nodes.push_back(r.team.robots[i].can.left_node_id);
    nodes.push_back(r.team.robots[i].can.right_node_id);
  }
  const double at_rest = spec.wheel_at_rest_radps.value;
  const double recover_t =
      FindMarker(r.events, spec.recover, Measured(detect_t) ? detect_t : m.from_s);
  m.recover_s = recover_t - m.from_s;
  if (Measured(m.from_s)) {
    const double until = Measured(recover_t) ? recover_t : std::numeric_limits<double>::infinity();
    m.commanded_stop_s = HoldsFrom(StopTicks(r.commands), m.from_s, until) - m.from_s;
    m.setpoints_zero_s = HoldsFrom(ZeroSetpoints(r.setpoints, nodes), m.from_s, until) - m.from_s;
    std::vector<std::pair<double, bool>> rest;
    for (const TruthSample& s : r.truth) rest.emplace_back(s.t_s, AtRest(s, safe_robots, at_rest));
    m.wheels_stopped_s = HoldsFrom(rest, m.from_s, until) - m.from_s;
  }
  if (spec.safe == "commanded_stop") m.safe_s = m.commanded_stop_s;
  if (spec.safe == "setpoints_zero") m.safe_s = m.setpoints_zero_s;
  if (spec.safe == "wheels_stopped") m.safe_s = m.wheels_stopped_s;
  if (Measured(m.from_s)) {
    m.notes.push_back("commanded stop " + Seconds(m.commanded_stop_s) + ", setpoints zero " +
                      Seconds(m.setpoints_zero_s) + ", wheels at rest " +
                      Seconds(m.wheels_stopped_s) + " after the fault");
  }

  // Ground-truth figures over the robots that still carry the payload.
  if (!r.truth.empty()) {
    TeamConfig carried = r.team;
    std::vector<TruthSample> truth = r.truth;
    std::vector<size_t> keep;
    for (size_t i = 0; i < r.team.robots.size(); ++i) {
      if (std::find(r.removed.begin(), r.removed.end(), r.team.robots[i].id) == r.removed.end()) {
        keep.push_back(i);
      }
    }
    carried.robots.clear();
    for (size_t i : keep) carried.robots.push_back(r.team.robots[i]);
    for (TruthSample& s : truth) {
      std::vector<Pose2> robots;
      for (size_t i : keep) robots.push_back(s.robots_W[i]);
      s.robots_W = robots;
    }
    const RunMetrics metrics = ComputeRunMetrics(carried, truth);
    m.distance_to_goal_m = metrics.distance_to_goal_m;
    m.min_clearance_m = metrics.min_clearance_m;
    m.max_inter_robot_error_m = metrics.max_inter_robot_error_m;
    m.collision_free = metrics.collision_free;
    m.at_rest_at_end = AtRest(r.truth.back(), RobotIndices(r.team, {}), at_rest);
  }

  if (spec.criteria.watchdog_robot && Measured(m.inject_s)) {
    const std::string robot = "robot=" + std::to_string(*spec.criteria.watchdog_robot);
    m.watchdog_left_s =
        FindMarker(r.events, "sim:watchdog_expired " + robot + " side=left", m.inject_s) -
        m.inject_s;
    m.watchdog_right_s =
        FindMarker(r.events, "sim:watchdog_expired " + robot + " side=right", m.inject_s) -
        m.inject_s;
    const std::vector<size_t> one = RobotIndices(r.team, {*spec.criteria.watchdog_robot});
    // From when its wheels were at rest and stayed so, to the end of the run or until its agent
    // was started again (which may drive them).
    const double until = FindMarker(
        r.events, "launcher:restart haul-agent-" + std::to_string(*spec.criteria.watchdog_robot),
        m.inject_s);
    size_t last = r.truth.size();
    while (last > 0 && Measured(until) && r.truth[last - 1].t_s >= until) --last;
    for (size_t k = last; k-- > 0;) {
      if (r.truth[k].t_s < m.inject_s || !AtRest(r.truth[k], one, at_rest)) break;
      m.watchdog_wheels_at_rest_s = r.truth[k].t_s - m.inject_s;
    }
    m.notes.push_back("robot " + std::to_string(*spec.criteria.watchdog_robot) +
                      "'s wheels: its controllers' watchdog expired " + Seconds(m.watchdog_left_s) +
                      " (left) and " + Seconds(m.watchdog_right_s) +
                      " (right) after the fault; wheels at rest from " +
                      Seconds(m.watchdog_wheels_at_rest_s) +
                      (Measured(until) ? " until its agent's restart" : " to the end"));
  }
  if (spec.criteria.rearmed_robot) {
    const std::string id = std::to_string(*spec.criteria.rearmed_robot);
    const double restart = FindMarker(r.events, "launcher:restart haul-agent-" + id, kBeforeAll);
    const double left = FindMarker(
        r.events,
        "sim:axis_state robot=" + id + " side=left node=" +
            std::to_string(RobotOf(r.team, *spec.criteria.rearmed_robot)->can.left_node_id) +
            " state=closed_loop_control",
        restart);
    const double right = FindMarker(
        r.events,
        "sim:axis_state robot=" + id + " side=right node=" +
            std::to_string(RobotOf(r.team, *spec.criteria.rearmed_robot)->can.right_node_id) +
            " state=closed_loop_control",
        restart);
    m.rearmed = Measured(left) && Measured(right);
    m.rearmed_s = std::max(left, right) - restart;
    m.notes.push_back("robot " + id + "'s axes back in closed-loop control " +
                      Seconds(m.rearmed_s) + " after its agent's restart");
  }
  if (spec.rogue) {
    const double from = FindMarker(r.events, "launcher:start haul-drill-rogue", kBeforeAll);
    const double to = r.planner_started_s;
    const std::vector<size_t> one = RobotIndices(r.team, {spec.rogue->robot});
    const RobotConfig* robot = RobotOf(r.team, spec.rogue->robot);
    bool still = Measured(from) && Measured(to) && to > from;
    size_t samples = 0;
    for (const TruthSample& s : r.truth) {
      if (s.t_s < from || s.t_s >= to) continue;
      ++samples;
      if (s.wheels_radps.empty() || s.wheels_radps[one[0]].first != 0.0 ||
          s.wheels_radps[one[0]].second != 0.0) {
        still = false;
      }
    }
    size_t setpoints = 0;
    for (const DrillSetpoint& p : r.setpoints) {
      if (p.t_s < from || p.t_s >= to) continue;
      if (p.node != robot->can.left_node_id && p.node != robot->can.right_node_id) continue;
      ++setpoints;
      if (p.vel_rev_s != 0.0) still = false;
    }
    m.rogue_wheels_still = still && samples > 0;
    const AgentCounts a = r.agent_counts.count(spec.rogue->robot)
                              ? r.agent_counts.at(spec.rogue->robot)
                              : AgentCounts{};
    m.notes.push_back(
        "rogue sent " + std::to_string(r.rogue.nan) + " NaN, " +
        std::to_string(r.rogue.out_of_range) + " out-of-range, " + std::to_string(r.rogue.expired) +
        " expired; agent " + std::to_string(spec.rogue->robot) + " counted " +
        std::to_string(a.commands.malformed) + " malformed, " + std::to_string(a.commands.out_of_range) +
        " out of range, " + std::to_string(a.commands.expired) + " expired (" + std::to_string(a.commands.accepted) +
        " accepted); alone with the rogue for " + Fixed(to - from, 2) +
        " s: " + std::to_string(samples) + " truth samples and " + std::to_string(setpoints) +
        " setpoints of its wheels, " + (m.rogue_wheels_still ? "all zero" : "NOT all zero"));
  }
  return m;
}

DrillVerdict JudgeDrill(const DrillSpec& spec, const DrillRecord& r, const DrillMeasures& m) {
  DrillVerdict v;
  const DrillCriteria& c = spec.criteria;
  auto miss = [&v](const std::string& line) { v.missed.push_back(line); };
  auto at_most = [&](const char* key, const std::optional<DrillValue>& limit, double measured,
                     const std::string& what) {
    if (!limit) return;
    if (!Measured(measured)) {
      miss(std::string(key) + ": " + what + " not measured (limit " + Fixed(limit->value, 3) +
           ", " + limit->text + ")");
    } else if (measured > limit->value) {
      miss(std::string(key) + ": " + what + " " + Fixed(measured, 3) + " > " +
           Fixed(limit->value, 3) + " (" + limit->text + ")");
    }
  };
  if (c.outcome) {
    const bool goal = r.planner_exit == 0;
    const bool stopped = r.planner_exit == 3 && m.at_rest_at_end;
    const bool ok = *c.outcome == DrillOutcome::kGoal      ? goal
                    : *c.outcome == DrillOutcome::kStopped ? stopped
                                                           : goal || stopped;
    if (!ok) {
      const char* want = *c.outcome == DrillOutcome::kGoal      ? "goal"
                         : *c.outcome == DrillOutcome::kStopped ? "stopped"
                                                                : "goal_or_stopped";
      miss(std::string("outcome: expected ") + want + ", got haul-planner exit " +
           std::to_string(r.planner_exit) +
           (m.at_rest_at_end ? ", wheels at rest at the end" : ", wheels NOT at rest at the end"));
    }
  }
  at_most("max_distance_to_goal_m", c.max_distance_to_goal_m, m.distance_to_goal_m,
          "distance to goal (m)");
  if (c.collision_free && *c.collision_free && !m.collision_free) {
    miss("collision_free: min clearance " + Fixed(m.min_clearance_m, 3) + " m < 0");
  }
  at_most("max_inter_robot_error_m", c.max_inter_robot_error_m, m.max_inter_robot_error_m,
          "max inter-robot error (m)");
  at_most("max_detect_s", c.max_detect_s, m.detect_s, "detect (" + spec.detect + ")");
  at_most("max_safe_s", c.max_safe_s, m.safe_s, "safe (" + spec.safe + ")");
  at_most("max_recover_s", c.max_recover_s, m.recover_s, "recover (" + spec.recover + ")");
  if (c.no_crash && *c.no_crash) {
    for (const ProcessOutcome& p : r.processes) {
      if (p.crashed)
        miss("no_crash: " + p.name + " #" + std::to_string(p.instance) + " " + p.outcome);
    }
  }
  if (c.watchdog_robot) {
    const std::string who = "watchdog_stop: robot " + std::to_string(*c.watchdog_robot);
    if (!Measured(m.watchdog_left_s) || !Measured(m.watchdog_right_s)) {
      miss(who + ": no watchdog_expired for both its axes in the events log");
    }
    at_most("watchdog_stop.max_s", c.watchdog_max_s, m.watchdog_wheels_at_rest_s,
            "its wheels at rest for good after (s)");
  }
  if (c.rearmed_robot && !m.rearmed) {
    miss("rearmed: robot " + std::to_string(*c.rearmed_robot) +
         "'s axes not both back in closed-loop control after its agent's restart");
  }
  if (spec.rogue && c.rogue_min_counted_fraction) {
    const double f = c.rogue_min_counted_fraction->value;
    const AgentCounts a = r.agent_counts.count(spec.rogue->robot)
                              ? r.agent_counts.at(spec.rogue->robot)
                              : AgentCounts{};
    if (!r.rogue.found || !a.found) {
      miss(std::string("rogue.min_counted_fraction: ") + (r.rogue.found ? "agent" : "rogue") +
           (r.rogue.found ? " counts not heard on its RobotStatus" : " report not written"));
    } else {
      auto check = [&](const char* kind, uint64_t sent, uint64_t counted) {
        if (sent == 0) {
          miss(std::string("rogue.min_counted_fraction: the rogue sent no ") + kind);
        } else if (static_cast<double>(counted) < f * static_cast<double>(sent)) {
          miss(std::string("rogue.min_counted_fraction: ") + kind + ": agent counted " +
               std::to_string(counted) + " of " + std::to_string(sent) + " sent (< " + Fixed(f, 2) +
               ")");
        }
      };
      check("NaN (malformed)", r.rogue.nan, a.commands.malformed);
      check("out-of-range", r.rogue.out_of_range, a.commands.out_of_range);
      check("expired", r.rogue.expired, a.commands.expired);
    }
  }
  if (spec.rogue && c.rogue_wheels_still && *c.rogue_wheels_still && !m.rogue_wheels_still) {
    miss("rogue.wheels_still_before_planner: robot " + std::to_string(spec.rogue->robot) +
         "'s wheels were not all zero (truth and setpoints) while the rogue alone spoke to it");
  }
  v.passed = v.missed.empty();
  return v;
}

std::string DrillTable(const std::vector<DrillReport>& reports) {
  std::ostringstream t;
  char line[512];
  std::snprintf(line, sizeof(line), "%-22s %-7s %9s %9s %10s %10s %12s %12s %7s\n", "drill",
                "verdict", "detect_s", "safe_s", "recover_s", "goal_m", "clearance_m",
                "inter_robot_m", "wall_s");
  t << line;
  for (const DrillReport& r : reports) {
    const DrillMeasures& m = r.measures;
    std::snprintf(line, sizeof(line), "%-22s %-7s %9s %9s %10s %10s %12s %12s %7s\n",
                  r.drill.c_str(), r.verdict.passed ? "PASS" : "FAIL", Fixed(m.detect_s, 3).c_str(),
                  Fixed(m.safe_s, 3).c_str(), Fixed(m.recover_s, 3).c_str(),
                  Fixed(m.distance_to_goal_m, 4).c_str(), Fixed(m.min_clearance_m, 3).c_str(),
                  Fixed(m.max_inter_robot_error_m, 4).c_str(), Fixed(r.wall_s, 1).c_str());
    t << line;
    for (const std::string& missed : r.verdict.missed) t << "    missed " << missed << "\n";
  }
  size_t passed = 0;
  for (const DrillReport& r : reports) passed += r.verdict.passed ? 1 : 0;
  t << passed << " passed, " << reports.size() - passed << " failed\n";
  return t.str();
}

std::string DrillJson(const std::vector<DrillReport>& reports) {
  JsonWriter w;
  w.BeginArray();
  for (const DrillReport& r : reports) {
    const DrillMeasures& m = r.measures;
    w.BeginObject().Key("drill").String(r.drill).Key("passed").Bool(r.verdict.passed);
    w.Key("missed").BeginArray();
    for (const std::string& s : r.verdict.missed) w.String(s);
    w.EndArray();
    w.Key("detect_s").Number(m.detect_s).Key("safe_s").Number(m.safe_s);
    w.Key("recover_s").Number(m.recover_s);
    w.Key("distance_to_goal_m").Number(m.distance_to_goal_m);
    w.Key("min_clearance_m").Number(m.min_clearance_m);
    w.Key("max_inter_robot_error_m").Number(m.max_inter_robot_error_m);
    w.Key("inject_s").Number(m.inject_s).Key("from_s").Number(m.from_s);
    w.Key("commanded_stop_s").Number(m.commanded_stop_s);
    w.Key("setpoints_zero_s").Number(m.setpoints_zero_s);
    w.Key("wheels_stopped_s").Number(m.wheels_stopped_s);
    w.Key("collision_free").Bool(m.collision_free);
    w.Key("notes").BeginArray();
    for (const std::string& s : m.notes) w.String(s);
    w.EndArray();
    w.Key("out_dir").String(r.out_dir).Key("wall_s").Number(r.wall_s).EndObject();
  }
  w.EndArray();
  return w.str() + "\n";
}

RogueCounts ReadRogueReport(const std::string& path) {
  RogueCounts c;
  if (access(path.c_str(), F_OK) != 0) return c;
  const YamlNode report = YamlNode::LoadFile(path);  // JSON is YAML
  report.ExpectKeys({"robot", "nan", "out_of_range", "expired"});
  const Bound kCount{0, 1e15, "commands"};
  c.nan = static_cast<uint64_t>(report.Child("nan").AsBoundedInteger(kCount));
  c.out_of_range = static_cast<uint64_t>(report.Child("out_of_range").AsBoundedInteger(kCount));
  c.expired = static_cast<uint64_t>(report.Child("expired").AsBoundedInteger(kCount));
  c.found = true;
  return c;
}

}  // namespace haul::bench
