// haul-drill: measuring a recorded run (MeasureDrill) and reading the rogue's report. Judging and
// the report formats: drill_judge.cc.
#include "drill_measure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <unistd.h>

#include "haul/bench/drill.h"
#include "haul/common/yaml_config.h"

namespace haul::bench {

std::string internal::Fixed(double v, int digits) {
  if (!Measured(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

AgentCounts internal::RogueAgentCounts(const DrillSpec& spec, const DrillRecord& r) {
  return r.agent_counts.count(spec.rogue->robot) ? r.agent_counts.at(spec.rogue->robot)
                                                 : AgentCounts{};
}

namespace {

using internal::Fixed;
using internal::Measured;
using internal::RogueAgentCounts;

// Before anything on the simulator's time (the launcher starts processes before its time 0).
constexpr double kBeforeAll = -1e9;

std::string Seconds(double v) { return Measured(v) ? Fixed(v, 3) + " s" : "not measured"; }

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The first event at or after `after_s` that the marker names (DrillSpec::detect).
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

namespace {

// When the fault was injected, and where the times count from (DrillSpec::from).
void MeasureInjection(const DrillSpec& spec, const DrillRecord& r, DrillMeasures* m) {
  m->inject_s = InjectTime(spec, r);
  m->from_s = m->inject_s;
  if (spec.from == DrillFrom::kLastMocapFrame && Measured(m->inject_s)) {
    m->from_s = LastFrameBefore(r.mocap_t_s, m->inject_s);
    if (Measured(m->from_s)) {
      m->notes.push_back("last mocap frame before the silence arrived " +
                         Fixed(m->from_s - m->inject_s, 3) + " s after the fault's start");
    }
  }
}

// The left and right CAN nodes of the robots at `robots` (team indices).
std::vector<uint32_t> NodesOf(const TeamConfig& team, const std::vector<size_t>& robots) {
  std::vector<uint32_t> nodes;
  for (size_t i : robots) {
    nodes.push_back(team.robots[i].can.left_node_id);
    nodes.push_back(team.robots[i].can.right_node_id);
  }
  return nodes;
}

// Every safe test (s after from_s), each held until `until_s`: commands, setpoints, wheels.
void MeasureSafeStates(const DrillSpec& spec, const DrillRecord& r, double until_s,
                       DrillMeasures* m) {
  const std::vector<size_t> safe_robots = RobotIndices(r.team, spec.safe_robots);
  const double at_rest = spec.wheel_at_rest_radps.value;
  m->commanded_stop_s = HoldsFrom(StopTicks(r.commands), m->from_s, until_s) - m->from_s;
  m->setpoints_zero_s =
      HoldsFrom(ZeroSetpoints(r.setpoints, NodesOf(r.team, safe_robots)), m->from_s, until_s) -
      m->from_s;
  std::vector<std::pair<double, bool>> rest;
  for (const TruthSample& s : r.truth) rest.emplace_back(s.t_s, AtRest(s, safe_robots, at_rest));
  m->wheels_stopped_s = HoldsFrom(rest, m->from_s, until_s) - m->from_s;
}

// detect, recover and safe, by the drill's markers and its safe test.
void MeasureTimes(const DrillSpec& spec, const DrillRecord& r, DrillMeasures* m) {
  const double detect_t = FindMarker(r.events, spec.detect, m->from_s);
  m->detect_s = detect_t - m->from_s;
  const double recover_t =
      FindMarker(r.events, spec.recover, Measured(detect_t) ? detect_t : m->from_s);
  m->recover_s = recover_t - m->from_s;
  if (Measured(m->from_s)) {
    const double until = Measured(recover_t) ? recover_t : std::numeric_limits<double>::infinity();
    MeasureSafeStates(spec, r, until, m);
  }
  if (spec.safe == "commanded_stop") m->safe_s = m->commanded_stop_s;
  if (spec.safe == "setpoints_zero") m->safe_s = m->setpoints_zero_s;
  if (spec.safe == "wheels_stopped") m->safe_s = m->wheels_stopped_s;
  if (Measured(m->from_s)) {
    m->notes.push_back("commanded stop " + Seconds(m->commanded_stop_s) + ", setpoints zero " +
                       Seconds(m->setpoints_zero_s) + ", wheels at rest " +
                       Seconds(m->wheels_stopped_s) + " after the fault");
  }
}

// Ground-truth figures over the robots that still carry the payload (not the removed ones).
void MeasureTruth(const DrillSpec& spec, const DrillRecord& r, DrillMeasures* m) {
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
  m->distance_to_goal_m = metrics.distance_to_goal_m;
  m->min_clearance_m = metrics.min_clearance_m;
  m->max_inter_robot_error_m = metrics.max_inter_robot_error_m;
  m->collision_free = metrics.collision_free;
  m->at_rest_at_end =
      AtRest(r.truth.back(), RobotIndices(r.team, {}), spec.wheel_at_rest_radps.value);
}

// From when the wheels of `robot` (team indices) were at rest and stayed so, after `inject_s`,
// to the end of the run or until `until_s` (s after inject_s; not measured when never).
double AtRestFor(const std::vector<TruthSample>& truth, const std::vector<size_t>& robot,
                 double inject_s, double until_s, double at_rest) {
  double since_s = kNotMeasured;
  size_t last = truth.size();
  while (last > 0 && Measured(until_s) && truth[last - 1].t_s >= until_s) --last;
  for (size_t k = last; k-- > 0;) {
    if (truth[k].t_s < inject_s || !AtRest(truth[k], robot, at_rest)) break;
    since_s = truth[k].t_s - inject_s;
  }
  return since_s;
}

// The watchdog robot's axes' watchdog trips and its wheels at rest (s after the fault).
void MeasureWatchdog(const DrillSpec& spec, const DrillRecord& r, DrillMeasures* m) {
  const uint32_t id = *spec.criteria.watchdog_robot;
  const std::string robot = "robot=" + std::to_string(id);
  m->watchdog_left_s =
      FindMarker(r.events, "sim:watchdog_expired " + robot + " side=left", m->inject_s) -
      m->inject_s;
  m->watchdog_right_s =
      FindMarker(r.events, "sim:watchdog_expired " + robot + " side=right", m->inject_s) -
      m->inject_s;
  // Until its agent was started again (which may drive them), if it was.
  const double until =
      FindMarker(r.events, "launcher:restart haul-agent-" + std::to_string(id), m->inject_s);
  m->watchdog_wheels_at_rest_s = AtRestFor(r.truth, RobotIndices(r.team, {id}), m->inject_s, until,
                                           spec.wheel_at_rest_radps.value);
  m->notes.push_back(
      "robot " + std::to_string(id) + "'s wheels: its controllers' watchdog expired " +
      Seconds(m->watchdog_left_s) + " (left) and " + Seconds(m->watchdog_right_s) +
      " (right) after the fault; wheels at rest from " + Seconds(m->watchdog_wheels_at_rest_s) +
      (Measured(until) ? " until its agent's restart" : " to the end"));
}

// When the axis of robot `id` on `side` at CAN `node` was back in closed-loop control after
// `after_s`.
double ClosedLoopAgain(const DrillRecord& r, const std::string& id, const char* side, uint32_t node,
                       double after_s) {
  return FindMarker(r.events,
                    "sim:axis_state robot=" + id + " side=" + side +
                        " node=" + std::to_string(node) + " state=closed_loop_control",
                    after_s);
}

// The rearmed robot's axes back in closed-loop control after its agent's restart.
void MeasureRearmed(const DrillSpec& spec, const DrillRecord& r, DrillMeasures* m) {
  const std::string id = std::to_string(*spec.criteria.rearmed_robot);
  const RobotConfig* robot = RobotOf(r.team, *spec.criteria.rearmed_robot);
  const double restart = FindMarker(r.events, "launcher:restart haul-agent-" + id, kBeforeAll);
  const double left = ClosedLoopAgain(r, id, "left", robot->can.left_node_id, restart);
  const double right = ClosedLoopAgain(r, id, "right", robot->can.right_node_id, restart);
  m->rearmed = Measured(left) && Measured(right);
  m->rearmed_s = std::max(left, right) - restart;
  m->notes.push_back("robot " + id + "'s axes back in closed-loop control " +
                     Seconds(m->rearmed_s) + " after its agent's restart");
}

// What the rogue's robot's wheels did while the rogue alone spoke to it, in [from_s, to_s).
struct AloneWithRogue {
  bool still = true;  // no truth wheel speed and no setpoint other than zero
  size_t samples = 0, setpoints = 0;
};

AloneWithRogue WatchRogueRobot(const DrillSpec& spec, const DrillRecord& r, double from_s,
                               double to_s) {
  AloneWithRogue a;
  const std::vector<size_t> one = RobotIndices(r.team, {spec.rogue->robot});
  const RobotConfig* robot = RobotOf(r.team, spec.rogue->robot);
  for (const TruthSample& s : r.truth) {
    if (s.t_s < from_s || s.t_s >= to_s) continue;
    ++a.samples;
    if (s.wheels_radps.empty() || s.wheels_radps[one[0]].first != 0.0 ||
        s.wheels_radps[one[0]].second != 0.0) {
      a.still = false;
    }
  }
  for (const DrillSetpoint& p : r.setpoints) {
    if (p.t_s < from_s || p.t_s >= to_s) continue;
    if (p.node != robot->can.left_node_id && p.node != robot->can.right_node_id) continue;
    ++a.setpoints;
    if (p.vel_rev_s != 0.0) a.still = false;
  }
  return a;
}

// The rogue's robot kept still before haul-planner started, and what each side counted.
void MeasureRogue(const DrillSpec& spec, const DrillRecord& r, DrillMeasures* m) {
  const double from = FindMarker(r.events, "launcher:start haul-drill-rogue", kBeforeAll);
  const double to = r.planner_started_s;
  const AloneWithRogue alone = WatchRogueRobot(spec, r, from, to);
  const bool still = Measured(from) && Measured(to) && to > from && alone.still;
  m->rogue_wheels_still = still && alone.samples > 0;
  const AgentCounts a = RogueAgentCounts(spec, r);
  m->notes.push_back(
      "rogue sent " + std::to_string(r.rogue.nan) + " NaN, " +
      std::to_string(r.rogue.out_of_range) + " out-of-range, " + std::to_string(r.rogue.expired) +
      " expired; agent " + std::to_string(spec.rogue->robot) + " counted " +
      std::to_string(a.commands.malformed) + " malformed, " +
      std::to_string(a.commands.out_of_range) + " out of range, " +
      std::to_string(a.commands.expired) + " expired (" + std::to_string(a.commands.accepted) +
      " accepted); alone with the rogue for " + Fixed(to - from, 2) + " s: " +
      std::to_string(alone.samples) + " truth samples and " + std::to_string(alone.setpoints) +
      " setpoints of its wheels, " + (m->rogue_wheels_still ? "all zero" : "NOT all zero"));
}

}  // namespace

DrillMeasures MeasureDrill(const DrillSpec& spec, const DrillRecord& r) {
  DrillMeasures m;
  MeasureInjection(spec, r, &m);
  MeasureTimes(spec, r, &m);
  if (!r.truth.empty()) MeasureTruth(spec, r, &m);
  if (spec.criteria.watchdog_robot && Measured(m.inject_s)) MeasureWatchdog(spec, r, &m);
  if (spec.criteria.rearmed_robot) MeasureRearmed(spec, r, &m);
  if (spec.rogue) MeasureRogue(spec, r, &m);
  return m;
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
