// haul-drill: judging a measured run against the drill's criteria (JudgeDrill), and the report
// formats (the summary table, the JSON list).
#include <cstdio>
#include <sstream>

#include "drill_measure.h"
#include "haul/bench/drill.h"
#include "haul/common/json_writer.h"

namespace haul::bench {
namespace {

using internal::Fixed;
using internal::Measured;
using internal::RogueAgentCounts;

// The criteria a drill missed, one line each, naming the criterion and the figures.
using Missed = std::vector<std::string>;

// `measured` against the drill's upper `limit`, when it sets one.
void AtMost(const char* key, const std::optional<DrillValue>& limit, double measured,
            const std::string& what, Missed* missed) {
  if (!limit) return;
  if (!Measured(measured)) {
    missed->push_back(std::string(key) + ": " + what + " not measured (limit " +
                      Fixed(limit->value, 3) + ", " + limit->text + ")");
  } else if (measured > limit->value) {
    missed->push_back(std::string(key) + ": " + what + " " + Fixed(measured, 3) + " > " +
                      Fixed(limit->value, 3) + " (" + limit->text + ")");
  }
}

const char* OutcomeName(DrillOutcome o) {
  return o == DrillOutcome::kGoal      ? "goal"
         : o == DrillOutcome::kStopped ? "stopped"
                                       : "goal_or_stopped";
}

// goal: haul-planner exit 0; stopped: exit 3 with every wheel at rest at the end.
void JudgeOutcome(DrillOutcome want, const DrillRecord& r, const DrillMeasures& m, Missed* missed) {
  const bool goal = r.planner_exit == 0;
  const bool stopped = r.planner_exit == 3 && m.at_rest_at_end;
  const bool ok = want == DrillOutcome::kGoal      ? goal
                  : want == DrillOutcome::kStopped ? stopped
                                                   : goal || stopped;
  if (ok) return;
  missed->push_back(
      std::string("outcome: expected ") + OutcomeName(want) + ", got haul-planner exit " +
      std::to_string(r.planner_exit) +
      (m.at_rest_at_end ? ", wheels at rest at the end" : ", wheels NOT at rest at the end"));
}

// The figures and times against their limits.
void JudgeFigures(const DrillSpec& spec, const DrillMeasures& m, Missed* missed) {
  const DrillCriteria& c = spec.criteria;
  AtMost("max_distance_to_goal_m", c.max_distance_to_goal_m, m.distance_to_goal_m,
         "distance to goal (m)", missed);
  if (c.collision_free && *c.collision_free && !m.collision_free) {
    missed->push_back("collision_free: min clearance " + Fixed(m.min_clearance_m, 3) + " m < 0");
  }
  AtMost("max_inter_robot_error_m", c.max_inter_robot_error_m, m.max_inter_robot_error_m,
         "max inter-robot error (m)", missed);
  AtMost("max_detect_s", c.max_detect_s, m.detect_s, "detect (" + spec.detect + ")", missed);
  AtMost("max_safe_s", c.max_safe_s, m.safe_s, "safe (" + spec.safe + ")", missed);
  AtMost("max_recover_s", c.max_recover_s, m.recover_s, "recover (" + spec.recover + ")", missed);
}

void JudgeNoCrash(const DrillRecord& r, Missed* missed) {
  for (const ProcessOutcome& p : r.processes) {
    if (p.crashed)
      missed->push_back("no_crash: " + p.name + " #" + std::to_string(p.instance) + " " +
                        p.outcome);
  }
}

// The robot's controllers stopped its wheels by their own watchdog, or its axes re-armed.
void JudgeControllers(const DrillCriteria& c, const DrillMeasures& m, Missed* missed) {
  if (c.watchdog_robot) {
    const std::string who = "watchdog_stop: robot " + std::to_string(*c.watchdog_robot);
    if (!Measured(m.watchdog_left_s) || !Measured(m.watchdog_right_s)) {
      missed->push_back(who + ": no watchdog_expired for both its axes in the events log");
    }
    AtMost("watchdog_stop.max_s", c.watchdog_max_s, m.watchdog_wheels_at_rest_s,
           "its wheels at rest for good after (s)", missed);
  }
  if (c.rearmed_robot && !m.rearmed) {
    missed->push_back("rearmed: robot " + std::to_string(*c.rearmed_robot) +
                      "'s axes not both back in closed-loop control after its agent's restart");
  }
}

// The agent counted at least `fraction` of what the rogue sent of one kind.
void JudgeCounted(const char* kind, uint64_t sent, uint64_t counted, double fraction,
                  Missed* missed) {
  if (sent == 0) {
    missed->push_back(std::string("rogue.min_counted_fraction: the rogue sent no ") + kind);
  } else if (static_cast<double>(counted) < fraction * static_cast<double>(sent)) {
    missed->push_back(std::string("rogue.min_counted_fraction: ") + kind + ": agent counted " +
                      std::to_string(counted) + " of " + std::to_string(sent) + " sent (< " +
                      Fixed(fraction, 2) + ")");
  }
}

void JudgeRogue(const DrillSpec& spec, const DrillRecord& r, const DrillMeasures& m,
                Missed* missed) {
  const DrillCriteria& c = spec.criteria;
  if (c.rogue_min_counted_fraction) {
    const double f = c.rogue_min_counted_fraction->value;
    const AgentCounts a = RogueAgentCounts(spec, r);
    if (!r.rogue.found || !a.found) {
      missed->push_back(
          std::string("rogue.min_counted_fraction: ") + (r.rogue.found ? "agent" : "rogue") +
          (r.rogue.found ? " counts not heard on its RobotStatus" : " report not written"));
    } else {
      JudgeCounted("NaN (malformed)", r.rogue.nan, a.commands.malformed, f, missed);
      JudgeCounted("out-of-range", r.rogue.out_of_range, a.commands.out_of_range, f, missed);
      JudgeCounted("expired", r.rogue.expired, a.commands.expired, f, missed);
    }
  }
  if (c.rogue_wheels_still && *c.rogue_wheels_still && !m.rogue_wheels_still) {
    missed->push_back("rogue.wheels_still_before_planner: robot " +
                      std::to_string(spec.rogue->robot) +
                      "'s wheels were not all zero (truth and setpoints) while the rogue alone "
                      "spoke to it");
  }
}

}  // namespace

DrillVerdict JudgeDrill(const DrillSpec& spec, const DrillRecord& r, const DrillMeasures& m) {
  DrillVerdict v;
  const DrillCriteria& c = spec.criteria;
  if (c.outcome) JudgeOutcome(*c.outcome, r, m, &v.missed);
  JudgeFigures(spec, m, &v.missed);
  if (c.no_crash && *c.no_crash) JudgeNoCrash(r, &v.missed);
  JudgeControllers(c, m, &v.missed);
  if (spec.rogue) JudgeRogue(spec, r, m, &v.missed);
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

}  // namespace haul::bench
