// haul-drill without running anything: drill files, values, the run's files, measuring a
// recorded run, judging it, and the report formats.
#include "haul/bench/drill.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "drill_files.h"
#include "drill_measure.h"
#include "haul/common/yaml_config.h"

namespace haul::bench {
namespace {

const std::string kDrills = HAUL_DRILL_DIR;
const std::string kTeam = kDrills + "/../../sim/scenarios/exp3_team.yaml";
const std::string kScenario = kDrills + "/../../sim/scenarios/exp3_demo.yaml";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string Drill(const std::string& body) {
  return "drill: t\ndescription: a test\nteam: " + kTeam + "\nscenario: " + kScenario + "\n" + body;
}

std::string LoadError(const std::string& text) {
  const std::string path = WriteTemp("bad.yaml", text);
  try {
    LoadDrill(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LoadDrill, ReadsEveryPart) {
  const std::string path = WriteTemp("good.yaml", Drill(R"(
team_overrides: {planner.on_robot_loss: replan, planner.robot_status_timeout_s: 0.7 * status_lease_s}
sim_events: [{time_s: 10, type: robot_removed, robot: 2}]
processes: [{time_s: 10, action: kill, process: haul-agent-2}]
rogue: {robot: 3, time_s: 1, duration_s: 2, rate_hz: 20}
planner_start_s: 3
measure: {detect: "planner:recover", safe: commanded_stop, recover: "planner:running"}
criteria:
  outcome: goal
  max_detect_s: status_lease_s
  watchdog_stop: {robot: 2, max_s: watchdog_timeout_s + 0.2}
)"));
  const DrillSpec s = LoadDrill(path);
  EXPECT_EQ(s.name, "t");
  ASSERT_EQ(s.team_overrides.size(), 2u);
  EXPECT_EQ(s.team_overrides[1].first, "planner.robot_status_timeout_s");
  EXPECT_EQ(s.team_overrides[1].second.text, "0.7 * status_lease_s");
  ASSERT_EQ(s.sim_event_types, (std::vector<std::string>{"robot_removed"}));
  ASSERT_EQ(s.processes.size(), 1u);
  EXPECT_EQ(s.processes[0].process, "haul-agent-2");
  ASSERT_TRUE(s.rogue.has_value());
  EXPECT_EQ(s.rogue->robot, 3u);
  EXPECT_DOUBLE_EQ(s.planner_start_s, 3.0);
  EXPECT_EQ(s.detect, "planner:recover");
  EXPECT_EQ(s.criteria.outcome, DrillOutcome::kGoal);
  EXPECT_EQ(s.criteria.max_detect_s->text, "status_lease_s");
  EXPECT_EQ(s.criteria.watchdog_robot, 2u);
}

TEST(LoadDrill, ABadFileNamesTheFileTheKeyAndTheValue) {
  EXPECT_NE(LoadError(Drill("measure: {}\ncriteria: {}\nsurprise: 1\n")).find("surprise"),
            std::string::npos);
  EXPECT_NE(LoadError(Drill("measure: {safe: soon}\ncriteria: {}\n"))
                .find("bad.yaml: measure.safe: expected commanded_stop, setpoints_zero or "
                      "wheels_stopped, got soon"),
            std::string::npos);
  EXPECT_NE(LoadError(Drill("measure: {detect: hold}\ncriteria: {}\n"))
                .find("measure.detect: expected a marker"),
            std::string::npos);
  EXPECT_NE(LoadError(Drill("measure: {}\ncriteria: {outcome: maybe}\n"))
                .find("criteria.outcome: expected one of goal, stopped, goal_or_stopped, got maybe"),
            std::string::npos);
  EXPECT_NE(LoadError(Drill("processes: [{time_s: 1, action: kill, process: haul-agent-9}]\n"
                            "measure: {}\ncriteria: {}\n"))
                .find("processes[0].process: no robot for haul-agent-9"),
            std::string::npos);
  EXPECT_NE(LoadError(Drill("processes: [{time_s: 1, action: pause, process: haul-planner}]\n"
                            "measure: {}\ncriteria: {}\n"))
                .find("processes[0].action: expected kill or restart, got pause"),
            std::string::npos);
  EXPECT_NE(LoadError(Drill("measure: {}\ncriteria: {watchdog_stop: {robot: 7, max_s: 1}}\n"))
                .find("criteria.watchdog_stop.robot: no robot 7"),
            std::string::npos);
  EXPECT_NE(LoadError(Drill("measure: {}\n")).find("criteria"), std::string::npos);
}

TEST(DrillValues, SumsOfVariablesAndNumbers) {
  const std::map<std::string, double> v{{"mocap_timeout_s", 0.1}, {"planner_tick_s", 0.02}};
  EXPECT_NEAR(EvaluateDrillValue("mocap_timeout_s + planner_tick_s", v), 0.12, 1e-12);
  EXPECT_NEAR(EvaluateDrillValue("2 * planner_tick_s - 0.01", v), 0.03, 1e-12);
  EXPECT_NEAR(EvaluateDrillValue("1e-3", v), 0.001, 1e-15);
  try {
    EvaluateDrillValue("lease_s + 1", v);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown variable 'lease_s' (known: mocap_timeout_s, planner_tick_s)");
  }
}

TEST(DrillValues, VariablesComeFromTheTeamTheScenarioAndTheDdsProfiles) {
  const std::map<std::string, double> v = DrillVariables(kTeam, kScenario);
  EXPECT_DOUBLE_EQ(v.at("mocap_timeout_s"), 0.1);
  EXPECT_DOUBLE_EQ(v.at("planner_tick_s"), 0.02);
  EXPECT_DOUBLE_EQ(v.at("robot_status_timeout_s"), 0.3);
  EXPECT_DOUBLE_EQ(v.at("watchdog_timeout_s"), 0.5);
  EXPECT_NEAR(v.at("status_lease_s"), 0.3, 1e-12);  // deploy/dds/haul_profiles.xml
  EXPECT_NEAR(v.at("command_lease_s"), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(v.at("cmd_timeout_s"), 0.25);
}

TEST(WriteDrillFiles, AppliesOverridesAndEventsAndKeepsTheProfilesReachable) {
  const std::string path = WriteTemp("files.yaml", Drill(R"(
team_overrides:
  planner.on_robot_loss: replan
  planner.robot_status_timeout_s: 0.5 * status_lease_s
  robots[*].agent.heartbeat_timeout_s: 0.12
scenario_overrides: {motors.heartbeat_period_s: 0.05}
sim_events: [{time_s: 10, type: robot_removed, robot: 2}]
measure: {}
criteria: {}
)"));
  const DrillSpec s = LoadDrill(path);
  const auto [team_file, scenario_file] = WriteDrillFiles(s, ::testing::TempDir());
  const TeamConfig team = LoadTeamConfig(team_file);
  EXPECT_EQ(team.planner.on_robot_loss, RobotLossPolicy::kReplan);
  EXPECT_NEAR(team.planner.robot_status_timeout_s, 0.15, 1e-12);
  for (const RobotConfig& r : team.robots) EXPECT_DOUBLE_EQ(r.agent.heartbeat_timeout_s, 0.12);
  EXPECT_EQ(team.dds.profiles_file[0], '/');
  const std::map<std::string, double> v = DrillVariables(team_file, scenario_file);
  EXPECT_DOUBLE_EQ(v.at("heartbeat_period_s"), 0.05);
  EXPECT_NEAR(v.at("status_lease_s"), 0.3, 1e-12);
  std::ifstream in(scenario_file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("robot_removed"), std::string::npos);

  const std::string bad =
      WriteTemp("bad_override.yaml", Drill("team_overrides: {planner.mocap_timeout_s: 2 * lease}\n"
                                           "measure: {}\ncriteria: {}\n"));
  try {
    WriteDrillFiles(LoadDrill(bad), ::testing::TempDir());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_override.yaml: team_overrides.planner."
                                         "mocap_timeout_s: unknown variable 'lease'"),
              std::string::npos)
        << e.what();
  }
}

TEST(WriteDrillFiles, AnOverrideTheTeamFileRefusesNamesTheDrillFile) {
  const std::string bad = WriteTemp(
      "bad_value.yaml",
      Drill("team_overrides: {planner.on_robot_loss: retry}\nmeasure: {}\ncriteria: {}\n"));
  try {
    WriteDrillFiles(LoadDrill(bad), ::testing::TempDir());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_value.yaml: the run's files are invalid"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("planner.on_robot_loss: expected one of stop, replan, wait, got retry"),
              std::string::npos);
  }
}

TEST(DrillFiles, EveryDrillInTheFolderLoadsAndItsValuesResolve) {
  const std::vector<std::string> files = ListDrillFiles(kDrills);
  ASSERT_GE(files.size(), 8u);
  for (const std::string& f : files) {
    DrillSpec s = LoadDrill(f);
    const auto [team, scenario] = WriteDrillFiles(s, ::testing::TempDir());
    ResolveCriteria(DrillVariables(team, scenario), &s);
    EXPECT_FALSE(s.description.empty()) << f;
  }
}

// ---- measuring and judging a recorded run ----------------------------------------------

TeamConfig TwoRobots() {
  return ParseTeamConfig(R"(
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 0, y_m: 0.5}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: r2, formation: {x_m: 0, y_m: -0.5}, can: {left_node_id: 3, right_node_id: 4}}
planner: {goal: [2, 0, 0], goal_tolerance_m: 0.02}
)",
                         "team.yaml");
}

DrillSpec RobotFailureSpec() {
  DrillSpec s;
  s.name = "robot_failure";
  s.sim_event_types = {"robot_removed"};
  s.processes = {{10.0, "kill", "haul-agent-2"}};
  s.detect = "planner:recover";
  s.safe = "commanded_stop";
  s.recover = "planner:running";
  s.criteria.outcome = DrillOutcome::kGoal;
  s.criteria.max_detect_s = DrillValue{"status_lease_s", 0.3};
  s.criteria.max_distance_to_goal_m = DrillValue{"0.02", 0.02};
  s.criteria.watchdog_robot = 2;
  s.criteria.watchdog_max_s = DrillValue{"watchdog_timeout_s + 0.2", 0.7};
  s.criteria.no_crash = true;
  return s;
}

// Robot 2's agent killed at 10.02 s; robot 2 removed at 10.0; the planner sees it 0.25 s later,
// stops the team (robot 1 only, robot 2 dropped) and goes on; robot 2's watchdog trips at 10.5.
DrillRecord RobotFailureRecord() {
  DrillRecord r;
  r.team = TwoRobots();
  r.events = {{10.0, "sim", "event robot_removed robot=2"},
              {10.02, "launcher", "kill haul-agent-2"},
              {10.27, "planner", "recover"},
              {10.52, "sim", "watchdog_expired robot=2 side=left node=3 timeout_s=0.5"},
              {10.52, "sim", "watchdog_expired robot=2 side=right node=4 timeout_s=0.5"},
              {10.80, "planner", "running"}};
  for (int k = 0; k <= 40; ++k) {
    const double t = 9.8 + 0.02 * k;
    DrillCommandTick tick{t, {{1, t >= 10.27}}};
    if (t < 10.27) tick.stop[2] = false;  // driving, until the planner drops it
    if (std::abs(t - 10.1) < 1e-6) tick.stop = {{1, true}, {2, true}};  // a passing all-STOP
    r.commands.push_back(tick);
  }
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.05 * k;
    const double x = std::min(2.0, 0.1 * t);
    TruthSample s{t, {x, 0, 0}, {{x, 0.5, 0}, {t < 10 ? x : 1.0, -0.5, 0}}, {}};
    const double w1 = t < 10.3 || t > 10.8 ? 3.0 : 0.0;
    const double w2 = t < 10.55 ? 3.0 : 0.0;
    s.wheels_radps = {{t >= 29.9 ? 0.0 : w1, t >= 29.9 ? 0.0 : w1}, {w2, w2}};
    r.truth.push_back(s);
  }
  r.removed = {2};
  r.planner_exit = 0;
  r.processes = {{"haul-agent-2", 1, "killed by the schedule (SIGKILL)", false, true},
                 {"haul-planner", 1, "exit 0", false, false}};
  return r;
}

TEST(MeasureDrill, TimesCountFromTheFaultAsApplied) {
  const DrillSpec spec = RobotFailureSpec();
  const DrillRecord record = RobotFailureRecord();
  const DrillMeasures m = MeasureDrill(spec, record);
  EXPECT_DOUBLE_EQ(m.inject_s, 10.0);  // the earlier of the removal and the kill
  EXPECT_NEAR(m.detect_s, 0.27, 1e-9);
  // Robot 2 is no longer commanded once dropped: the stop is robot 1's first STOP that lasts
  // (not the passing all-STOP tick at 10.1 s).
  EXPECT_NEAR(m.commanded_stop_s, 0.28, 1e-9);
  EXPECT_NEAR(m.safe_s, m.commanded_stop_s, 1e-12);
  EXPECT_NEAR(m.recover_s, 0.80, 1e-9);
  EXPECT_NEAR(m.watchdog_left_s, 0.52, 1e-9);
  EXPECT_NEAR(m.watchdog_right_s, 0.52, 1e-9);
  EXPECT_NEAR(m.watchdog_wheels_at_rest_s, 0.55, 1e-9);
  // Robot 2 stood still from 10 s while robot 1 went on: not an inter-robot error once it is
  // out from under the payload.
  EXPECT_NEAR(m.max_inter_robot_error_m, 0.0, 1e-12);
  EXPECT_NEAR(m.distance_to_goal_m, 0.0, 1e-12);
  EXPECT_TRUE(m.at_rest_at_end);
  const DrillVerdict v = JudgeDrill(spec, record, m);
  EXPECT_TRUE(v.passed) << v.missed.front();
}

TEST(JudgeDrill, AFailingDrillNamesEachCriterionItMissed) {
  DrillSpec spec = RobotFailureSpec();
  spec.criteria.max_detect_s = DrillValue{"0.7 * status_lease_s", 0.21};
  DrillRecord record = RobotFailureRecord();
  record.planner_exit = 3;
  record.processes.push_back(
      {"haul-mocap-bridge", 1, "ended by signal Segmentation fault", true, false});
  record.truth.back().payload_W.x_m = 1.9;
  const DrillVerdict v = JudgeDrill(spec, record, MeasureDrill(spec, record));
  EXPECT_FALSE(v.passed);
  ASSERT_EQ(v.missed.size(), 4u);
  EXPECT_EQ(v.missed[0],
            "outcome: expected goal, got haul-planner exit 3, wheels at rest at the end");
  EXPECT_EQ(v.missed[1], "max_distance_to_goal_m: distance to goal (m) 0.100 > 0.020 (0.02)");
  EXPECT_EQ(v.missed[2],
            "max_detect_s: detect (planner:recover) 0.270 > 0.210 (0.7 * status_lease_s)");
  EXPECT_EQ(v.missed[3], "no_crash: haul-mocap-bridge #1 ended by signal Segmentation fault");
}

TEST(MeasureDrill, WithoutTheMarkerTheTimeIsNotMeasuredAndTheCriterionMissed) {
  const DrillSpec spec = RobotFailureSpec();
  DrillRecord record = RobotFailureRecord();
  record.events.erase(record.events.begin() + 2);  // the planner never entered recover
  const DrillMeasures m = MeasureDrill(spec, record);
  EXPECT_FALSE(std::isfinite(m.detect_s));
  const DrillVerdict v = JudgeDrill(spec, record, m);
  ASSERT_FALSE(v.passed);
  EXPECT_EQ(v.missed[0].rfind("max_detect_s: detect (planner:recover) not measured", 0), 0u);
}

TEST(MeasureDrill, FromTheLastMocapFrameAndTheSetpointsOnTheBus) {
  DrillSpec spec;
  spec.sim_event_types = {"mocap_dropout"};
  spec.from = DrillFrom::kLastMocapFrame;
  spec.detect = "planner:hold";
  spec.safe = "setpoints_zero";
  DrillRecord r;
  r.team = TwoRobots();
  r.events = {{12.0, "sim", "event mocap_dropout duration_s=0.5"}, {12.11, "planner", "hold"}};
  for (int k = 0; k < 120; ++k) r.mocap_t_s.push_back(11.0 + k / 120.0 + 0.006);
  const double last = r.mocap_t_s.back();
  for (int k = 0; k < 60; ++k) r.mocap_t_s.push_back(12.5 + k / 120.0 + 0.006);
  for (double t : {11.9, 12.2, 12.3}) {
    for (uint32_t node = 1; node <= 4; ++node) {
      r.setpoints.push_back({t, node, t < 12 ? 1.0f : (t < 12.25 && node == 3 ? 0.5f : 0.0f)});
    }
  }
  const DrillMeasures m = MeasureDrill(spec, r);
  EXPECT_NEAR(m.from_s, last, 1e-9);
  EXPECT_NEAR(m.detect_s, 12.11 - last, 1e-9);
  EXPECT_NEAR(m.setpoints_zero_s, 12.3 - last, 1e-9);  // node 3 was still at 0.5 at 12.2
}

TEST(MeasureDrill, TheRogueAloneMustNotMoveAWheel) {
  DrillSpec spec;
  spec.rogue = DrillRogue{2, 1.0, 3.0, 30.0};
  spec.criteria.rogue_wheels_still = true;
  spec.criteria.rogue_min_counted_fraction = DrillValue{"0.9", 0.9};
  DrillRecord r;
  r.team = TwoRobots();
  r.events = {{1.0, "launcher", "start haul-drill-rogue"}};
  r.planner_started_s = 4.0;
  for (int k = 0; k < 250; ++k) {
    TruthSample s{0.02 * k, {}, {{0, 0.5, 0}, {0, -0.5, 0}}, {{0, 0}, {0, 0}}};
    r.truth.push_back(s);
  }
  r.setpoints = {{2.0, 3, 0.0f}, {2.0, 4, 0.0f}};
  r.rogue = {true, 30, 30, 30};
  r.agent_counts[2].found = true;
  r.agent_counts[2].commands = {0, 30, 29, 30, 0, 0};  // accepted, malformed, range, expired
  const DrillMeasures still = MeasureDrill(spec, r);
  EXPECT_TRUE(JudgeDrill(spec, r, still).passed);
  EXPECT_NE(still.notes.back().find("alone with the rogue for 3.00 s: 150 truth samples and 2 "
                                    "setpoints of its wheels, all zero"),
            std::string::npos)
      << still.notes.back();
  r.setpoints.push_back({3.0, 4, 0.1f});  // one non-zero setpoint while the rogue spoke
  r.agent_counts[2].commands.out_of_range = 20;
  const DrillVerdict v = JudgeDrill(spec, r, MeasureDrill(spec, r));
  ASSERT_EQ(v.missed.size(), 2u);
  EXPECT_EQ(v.missed[0],
            "rogue.min_counted_fraction: out-of-range: agent counted 20 of 30 sent (< 0.90)");
  EXPECT_EQ(v.missed[1].rfind("rogue.wheels_still_before_planner: robot 2's wheels", 0), 0u);
}

TEST(PlanStateChanges, ARestartedPlannerThatSaysRunningAtOnceIsANewEvent) {
  PlanStateChanges changes;
  EXPECT_TRUE(changes.Take(100, "wait_for_team"));
  EXPECT_TRUE(changes.Take(100, "running"));
  EXPECT_FALSE(changes.Take(100, "running"));  // every tick repeats the state
  // Killed and restarted: the drill first hears the new process already running.
  EXPECT_TRUE(changes.Take(200, "running"));
  EXPECT_FALSE(changes.Take(200, "running"));
  EXPECT_TRUE(changes.Take(200, "goal"));
}

TEST(DrillLogs, ReadsTheRoguesReport) {
  const std::string path = ::testing::TempDir() + "/rogue.json";
  std::ofstream(path) << "{\"robot\": 2, \"nan\": 10, \"out_of_range\": 11, \"expired\": 12}\n";
  const RogueCounts r = ReadRogueReport(path);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.nan, 10u);
  EXPECT_EQ(r.out_of_range, 11u);
  EXPECT_EQ(r.expired, 12u);
  EXPECT_FALSE(ReadRogueReport(path + ".missing").found);
  std::ofstream(path) << "{\"robot\": 2, \"nan\": -1, \"out_of_range\": 0, \"expired\": 0}\n";
  EXPECT_THROW(ReadRogueReport(path), ConfigError);
}

TEST(DrillReports, TableAndJsonCarryTheFigures) {
  DrillReport pass;
  pass.drill = "disturbance";
  pass.verdict.passed = true;
  pass.measures.distance_to_goal_m = 0.0051;
  DrillReport fail;
  fail.drill = "mocap_dropout";
  fail.verdict.missed = {"max_safe_s: safe (commanded_stop) 0.130 > 0.120 (x)"};
  fail.measures.safe_s = 0.13;
  const std::string table = DrillTable({pass, fail});
  EXPECT_NE(table.find("disturbance"), std::string::npos);
  EXPECT_NE(table.find("PASS"), std::string::npos);
  EXPECT_NE(table.find("missed max_safe_s"), std::string::npos);
  EXPECT_NE(table.find("1 passed, 1 failed"), std::string::npos);
  const std::string json = DrillJson({pass, fail});
  for (const char* key : {"\"drill\":", "\"passed\":", "\"missed\":", "\"detect_s\":",
                          "\"safe_s\":", "\"recover_s\":", "\"distance_to_goal_m\":",
                          "\"min_clearance_m\":", "\"max_inter_robot_error_m\":"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  EXPECT_NE(json.find("\"missed\":[]"), std::string::npos);
  EXPECT_NE(json.find("\"safe_s\":0.13"), std::string::npos);
  EXPECT_NE(json.find("\"detect_s\":null"), std::string::npos);
}

}  // namespace
}  // namespace haul::bench
