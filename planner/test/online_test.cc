#include "haul/planner/online.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <set>
#include <string>

#include "haul/common/clock.h"
#include "haul/planner/methods.h"
#include "haul/planner/testing/team_world.h"

namespace haul::planner {
namespace {

constexpr double kTickS = 0.02;  // 50 Hz

const char* kTwoRobots = R"(
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 0.5, y_m: 0}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: r2, formation: {x_m: -0.5, y_m: 0}, can: {left_node_id: 3, right_node_id: 4}}
planner: {goal: [1, 0, 0], steps: 5, step_time_s: 2, start_timeout_s: 2, goal_tolerance_m: 0.02,
          goal_hold_s: 0.2}
)";

const char* kThreeRobots = R"(
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 0.5, y_m: 0.3}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: r2, formation: {x_m: -0.5, y_m: 0.3}, can: {left_node_id: 3, right_node_id: 4}}
  - {id: 3, mocap_body: r3, formation: auto, can: {left_node_id: 5, right_node_id: 6}}
planner: {goal: [1, 0, 0], steps: 5, step_time_s: 2, start_timeout_s: 2, goal_tolerance_m: 0.02,
          goal_hold_s: 0.2, on_robot_loss: replan, robot_status_timeout_s: 0.15}
)";

// Where kThreeRobots' robots really stand (robot 3 is `auto` in the controller's file).
const char* kThreeRobotsWorld = R"(
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 0.5, y_m: 0.3}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: r2, formation: {x_m: -0.5, y_m: 0.3}, can: {left_node_id: 3, right_node_id: 4}}
  - {id: 3, mocap_body: r3, formation: {x_m: 0, y_m: -0.6}, can: {left_node_id: 5, right_node_id: 6}}
planner: {goal: [1, 0, 0]}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The controller in a loop with a kinematic team: every tick the team's latest mocap frame and
// statuses go in, the commands go to the team, and the clocks move one period.
class Loop {
 public:
  // The controller reads `yaml`; the team stands as `world_yaml` says (default: the same).
  explicit Loop(const std::string& yaml, double robot_yaw_offset_rad = 0.0,
                const std::string& world_yaml = "")
      : config_(ParseTeamConfig(yaml, "team.yaml")),
        controller_(config_),
        world_(ParseTeamConfig(world_yaml.empty() ? yaml : world_yaml, "world.yaml"),
               {0.0, 0.0, 0.0}, robot_yaw_offset_rad) {}

  OnlineOutputs Tick() {
    if (mocap_on) {
      inputs_.mocap.has_frame = true;
      inputs_.mocap.frame = world_.Frame(mono_.NowNs());
      inputs_.mocap.received_ns = mono_.NowNs();
      auto& bodies = inputs_.mocap.frame.bodies;
      for (auto it = bodies.begin(); it != bodies.end();) {
        it = hidden_bodies.count(it->name) ? bodies.erase(it) : it + 1;
      }
    }
    for (uint32_t id : world_.ids()) {
      if (silent_agents.count(id)) continue;
      msg::RobotStatus s = world_.Status(id, wall_.NowNs());
      if (id == faulty_agent) s.fault_bits |= fault_bits;
      inputs_.statuses[id] = {s, mono_.NowNs()};
    }
    const OnlineOutputs out = controller_.Tick({mono_.NowNs(), wall_.NowNs()}, inputs_);
    for (const msg::RobotCommand& c : out.commands) {
      ExpectAnAgentAccepts(c);
      world_.Apply(c, wall_.NowNs());
    }
    mono_.AdvanceS(kTickS);
    wall_.AdvanceS(kTickS);
    world_.Step(kTickS, wall_.NowNs());
    return out;
  }

  // Ticks until the controller is done or `max_s` passed; returns the ticks run.
  int RunUntilDone(double max_s) {
    int ticks = 0;
    while (!controller_.done() && ticks * kTickS < max_s) {
      Tick();
      ++ticks;
    }
    return ticks;
  }

  void RunFor(double s) {
    for (int i = 0; i < static_cast<int>(std::lround(s / kTickS)); ++i) Tick();
  }

  // What haul-agent checks before it uses a command, plus the wheel limit it would clamp to.
  void ExpectAnAgentAccepts(const msg::RobotCommand& c) const {
    EXPECT_EQ(msg::CheckRobotCommand(c), "");
    const RobotConfig* r = config_.FindRobot(c.robot_id);
    ASSERT_NE(r, nullptr);
    EXPECT_LE(std::abs(c.twist.linear_mps), r->max_linear_mps + 1e-9);
    EXPECT_LE(std::abs(c.twist.angular_radps), r->max_angular_radps + 1e-9);
    const double wheel = (std::abs(c.twist.linear_mps) +
                          std::abs(c.twist.angular_radps) * 0.5 * r->wheel_separation_m) /
                         r->wheel_radius_m;
    EXPECT_LE(wheel, r->max_wheel_speed_radps + 1e-6);
  }

  OnlineController& controller() { return controller_; }
  planner::testing::TeamWorld& world() { return world_; }

  bool mocap_on = true;
  std::set<std::string> hidden_bodies;
  std::set<uint32_t> silent_agents;
  uint32_t faulty_agent = 0;
  uint32_t fault_bits = msg::kFaultLeftMotor;  // what faulty_agent reports

 private:
  TeamConfig config_;
  OnlineController controller_;
  planner::testing::TeamWorld world_;
  OnlineInputs inputs_;
  ManualClock mono_{1'000'000'000};
  ManualClock wall_{1'700'000'000'000'000'000};
};

bool AllStop(const OnlineOutputs& out, size_t robots) {
  if (out.commands.size() != robots) return false;
  for (const msg::RobotCommand& c : out.commands) {
    if (c.mode != msg::RobotMode::kStop) return false;
  }
  return true;
}

TEST(OnlineController, AcceptsAFormationWithinTolerance) {
  Loop loop(Replace(kTwoRobots, "x_m: -0.5", "x_m: -0.53"), 0.0, kTwoRobots);
  loop.Tick();
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning);
  ASSERT_EQ(loop.controller().formation().size(), 2u);
  EXPECT_NEAR(loop.controller().formation()[1].x_m, -0.5, 1e-9);  // measured, not configured
}

TEST(OnlineController, RefusesAFormationBeyondToleranceNamingRobotAndDistance) {
  Loop loop(Replace(kTwoRobots, "x_m: -0.5", "x_m: -0.8"), 0.0, kTwoRobots);
  loop.Tick();
  EXPECT_EQ(loop.controller().state(), OnlineState::kStopped);
  loop.RunUntilDone(1.0);
  EXPECT_TRUE(loop.controller().done());
  EXPECT_EQ(loop.controller().exit_code(), kExitConfig);
  EXPECT_EQ(loop.controller().exit_message(),
            "formation check failed: robot 2 ('r2') is 0.300 m from its configured offset "
            "(-0.800, 0.000) in the payload frame, measured (-0.500, 0.000); "
            "formation_tolerance_m is 0.050");
}

TEST(OnlineController, AutoFormationIsMeasuredFromMocap) {
  Loop loop(kThreeRobots, 0.0, kThreeRobotsWorld);
  loop.Tick();
  ASSERT_EQ(loop.controller().state(), OnlineState::kRunning);
  const Vec2 third = loop.controller().formation()[2];
  EXPECT_NEAR(third.x_m, 0.0, 1e-9);
  EXPECT_NEAR(third.y_m, -0.6, 1e-9);
}

TEST(OnlineController, StartTimeoutNamesTheMissingBody) {
  Loop loop(kTwoRobots);
  loop.hidden_bodies = {"r2"};
  const int ticks = loop.RunUntilDone(5.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
  EXPECT_EQ(loop.controller().exit_message(),
            "team not ready after 2.0 s (start_timeout_s 2.0); mocap bodies not tracked: r2");
  EXPECT_LE(ticks * kTickS, 2.0 + 0.2 + 2 * kTickS);  // start timeout + goal_hold_s
}

TEST(OnlineController, StartTimeoutSaysWhenNoMocapArrives) {
  Loop loop(kTwoRobots);
  loop.mocap_on = false;
  loop.RunUntilDone(5.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
  EXPECT_EQ(loop.controller().exit_message(),
            "team not ready after 2.0 s (start_timeout_s 2.0); no mocap frame received yet (is "
            "haul-mocap-bridge running?)");
}

TEST(OnlineController, StartTimeoutNamesTheMissingAgent) {
  Loop loop(kTwoRobots);
  loop.silent_agents = {2};
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(AllStop(loop.Tick(), 2));  // held stopped while waiting
  }
  loop.RunUntilDone(5.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
  EXPECT_EQ(loop.controller().exit_message(),
            "team not ready after 2.0 s (start_timeout_s 2.0); robot 2: no RobotStatus received "
            "(is its haul-agent running?)");
  EXPECT_TRUE(loop.Tick().commands.empty());  // silence once done
}

TEST(OnlineController, MocapStallStopsTheTeamWithinDeadlinePlusOneTickAndResumes) {
  Loop loop(kTwoRobots);
  loop.RunFor(2.0);
  ASSERT_EQ(loop.controller().state(), OnlineState::kRunning);
  const Pose2 before = loop.world().payload_W();
  loop.mocap_on = false;
  // mocap_timeout_s is 0.1: by the tick after it every command is STOP.
  int ticks_to_stop = 0;
  while (!AllStop(loop.Tick(), 2)) ++ticks_to_stop;
  EXPECT_LE((ticks_to_stop + 1) * kTickS, 0.1 + kTickS + 1e-9);
  EXPECT_EQ(loop.controller().state(), OnlineState::kHold);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(AllStop(loop.Tick(), 2));
  const Pose2 held = loop.world().payload_W();
  EXPECT_LT(Distance(Position(before), Position(held)), 0.1);
  loop.mocap_on = true;
  loop.Tick();
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning);
  loop.RunUntilDone(30.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitGoal) << loop.controller().exit_message();
}

TEST(OnlineController, RobotFaultStopsTheTeamThenFallsSilent) {
  Loop loop(kTwoRobots);
  loop.RunFor(1.0);
  loop.faulty_agent = 2;
  EXPECT_TRUE(AllStop(loop.Tick(), 2));
  EXPECT_EQ(loop.controller().state(), OnlineState::kStopped);
  EXPECT_EQ(loop.controller().exit_message(),
            "robot lost: robot 2: agent reports a fault (state active, fault bits 0x4)");
  loop.RunUntilDone(1.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
  EXPECT_TRUE(loop.Tick().commands.empty());
}

TEST(OnlineController, ARejectedCommandIsNotARobotFault) {
  Loop loop(kTwoRobots);
  loop.RunFor(1.0);
  loop.faulty_agent = 2;
  loop.fault_bits = msg::kFaultBadCommand;  // e.g. a command that expired on the way
  loop.RunFor(0.5);
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning) << loop.controller().exit_message();
  EXPECT_EQ(loop.controller().team().size(), 2u);
}

TEST(OnlineController, WarmUpSolvesButLeavesTheControllerAsItWas) {
  Loop loop(kTwoRobots);
  EXPECT_GT(loop.controller().WarmUp(), 0.0);
  EXPECT_EQ(loop.controller().state(), OnlineState::kWaitForTeam);
  EXPECT_EQ(loop.controller().solves(), 0);
  loop.RunUntilDone(30.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitGoal) << loop.controller().exit_message();
}

TEST(OnlineController, ReachesTheGoalThenHoldsStopThenIsDone) {
  Loop loop(kTwoRobots);
  loop.RunUntilDone(30.0);
  ASSERT_TRUE(loop.controller().done());
  EXPECT_EQ(loop.controller().exit_code(), kExitGoal) << loop.controller().exit_message();
  EXPECT_LE(Distance(Position(loop.world().payload_W()), {1.0, 0.0}), 0.02);
  EXPECT_EQ(loop.controller().exit_message().rfind("goal reached: centroid ", 0), 0u);
  EXPECT_GT(loop.controller().solves(), 100);
}

// Issue 16: every method drives the same online loop. Each baseline plans the same mission to
// the goal, through the same states and commands as fg; the status names no method, the
// commands are what the agents check.
TEST(OnlineController, EveryPlanningMethodReachesTheGoal) {
  for (const char* method : kPlannerMethodNames) {
    Loop loop(Replace(kTwoRobots, "planner: {", std::string("planner: {method: ") + method + ", "));
    loop.RunUntilDone(30.0);
    ASSERT_TRUE(loop.controller().done()) << method;
    EXPECT_EQ(loop.controller().exit_code(), kExitGoal)
        << method << ": " << loop.controller().exit_message();
    EXPECT_LE(Distance(Position(loop.world().payload_W()), {1.0, 0.0}), 0.02) << method;
    EXPECT_GT(loop.controller().solves(), 100) << method;
  }
}

// The team file's names and the planner's are one list.
TEST(OnlineController, TheTeamFilesMethodsAreThePlannersMethods) {
  std::vector<std::string> names(std::begin(kPlannerMethodNames), std::end(kPlannerMethodNames));
  EXPECT_EQ(names, PlannerMethods());
}

TEST(OnlineController, GoalStateSendsStopForGoalHold) {
  Loop loop(kTwoRobots);
  for (int i = 0; i < 1500 && loop.controller().state() != OnlineState::kGoal; ++i) loop.Tick();
  ASSERT_EQ(loop.controller().state(), OnlineState::kGoal);
  int stops = 0;
  while (!loop.controller().done()) {
    const OnlineOutputs out = loop.Tick();
    if (!loop.controller().done()) {
      EXPECT_TRUE(AllStop(out, 2));
      EXPECT_EQ(out.status.termination, msg::PlanTermination::kGoalReached);
      ++stops;
    }
  }
  EXPECT_NEAR(stops * kTickS, 0.2, 2 * kTickS);
}

TEST(OnlineController, PivotsToTheTravelHeadingBeforeDriving) {
  Loop loop(kTwoRobots, /*robot_yaw_offset_rad=*/1.2);
  const OnlineOutputs first = loop.Tick();
  ASSERT_EQ(first.commands.size(), 2u);
  for (const msg::RobotCommand& c : first.commands) {
    EXPECT_EQ(c.mode, msg::RobotMode::kPivot);
    EXPECT_EQ(c.twist.linear_mps, 0.0);
    EXPECT_LT(c.twist.angular_radps, 0.0);  // toward heading 0, the shorter way
    EXPECT_NEAR(c.target_heading_rad, 0.0, 0.05);
  }
  bool drove = false;
  for (int i = 0; i < 200 && !drove; ++i) {
    for (const msg::RobotCommand& c : loop.Tick().commands) {
      if (c.mode != msg::RobotMode::kDrive) continue;
      drove = true;
      EXPECT_LE(std::abs(WrapAngle(loop.world().robot_W(c.robot_id).yaw_rad)), 0.06);
    }
  }
  EXPECT_TRUE(drove);
}

TEST(OnlineController, CommandsCarryExpirySequenceAndSourceFrame) {
  Loop loop(kTwoRobots);
  const OnlineOutputs a = loop.Tick();
  const OnlineOutputs b = loop.Tick();
  ASSERT_EQ(a.commands.size(), 2u);
  ASSERT_EQ(b.commands.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.commands[i].expires_ns - a.commands[i].created_at_ns, 100'000'000);
    EXPECT_EQ(b.commands[i].sequence_number, a.commands[i].sequence_number + 1);
    EXPECT_EQ(b.commands[i].robot_id, a.commands[i].robot_id);
  }
  EXPECT_EQ(a.commands[0].source_frame_number, 1u);
  EXPECT_EQ(b.commands[0].source_frame_number, 2u);
  EXPECT_EQ(b.status.mocap_frame_number, 2u);
  EXPECT_EQ(b.status.total_steps, 5u);
  EXPECT_GT(b.status.horizon_poses.size(), 1u);
  EXPECT_GT(b.status.tick_time_ms, 0.0);
}

TEST(OnlineController, ReplansWithTheRemainingRobotsAfterALoss) {
  Loop loop(kThreeRobots, 0.0, kThreeRobotsWorld);
  loop.RunFor(2.0);
  ASSERT_EQ(loop.controller().state(), OnlineState::kRunning);
  loop.silent_agents = {3};
  loop.world().Freeze(3);
  // robot_status_timeout_s is 0.15: the team is stopped within 200 ms.
  int ticks = 1;
  while (loop.Tick().commands.size() != 2) ++ticks;
  EXPECT_LE(ticks * kTickS, 0.2);
  EXPECT_EQ(loop.controller().state(), OnlineState::kRecover);
  EXPECT_EQ(loop.controller().team(), (std::vector<uint32_t>{1, 2}));
  loop.RunFor(0.3);
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning);
  for (int i = 0; i < 20; ++i) {
    for (const msg::RobotCommand& c : loop.Tick().commands) EXPECT_NE(c.robot_id, 3u);
  }
  EXPECT_EQ(loop.controller().formation().size(), 2u);
}

TEST(OnlineController, WaitsForALostRobotToComeBackThenGoesOnWithIt) {
  Loop loop(Replace(kTwoRobots, "goal_hold_s: 0.2", "goal_hold_s: 0.2, on_robot_loss: wait"));
  loop.RunFor(1.0);
  ASSERT_EQ(loop.controller().state(), OnlineState::kRunning);
  loop.silent_agents = {2};  // its agent was killed; systemd restarts it
  loop.world().Freeze(2);
  loop.RunFor(0.32);
  EXPECT_EQ(loop.controller().state(), OnlineState::kRecover);
  for (int i = 0; i < 50; ++i) {
    const OnlineOutputs out = loop.Tick();
    EXPECT_TRUE(AllStop(out, 2)) << "the whole team holds STOP while robot 2 is away";
  }
  EXPECT_EQ(loop.controller().state(), OnlineState::kRecover);
  loop.silent_agents.clear();
  loop.world().Unfreeze(2);
  loop.RunFor(0.1);
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning);
  EXPECT_EQ(loop.controller().team(), (std::vector<uint32_t>{1, 2}));
  loop.RunUntilDone(60.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitGoal) << loop.controller().exit_message();
}

TEST(OnlineController, StopsWhenALostRobotIsNotBackWithinTheStartTimeout) {
  Loop loop(Replace(kTwoRobots, "goal_hold_s: 0.2", "goal_hold_s: 0.2, on_robot_loss: wait"));
  loop.RunFor(1.0);
  loop.silent_agents = {1};
  loop.RunFor(0.32 + 2.0 + 0.1);  // start_timeout_s is 2
  EXPECT_EQ(loop.controller().state(), OnlineState::kStopped);
  EXPECT_NE(loop.controller().exit_message().find("not back within 2.0 s (start_timeout_s): "
                                                  "robot 1: no RobotStatus"),
            std::string::npos)
      << loop.controller().exit_message();
  loop.RunUntilDone(1.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
}

TEST(OnlineController, StopsOnRobotLossWhenThePolicyIsStop) {
  Loop loop(kTwoRobots);
  loop.RunFor(1.0);
  loop.silent_agents = {1};
  loop.RunFor(0.32);
  EXPECT_EQ(loop.controller().state(), OnlineState::kStopped);
  EXPECT_EQ(
      loop.controller().exit_message().rfind("robot lost: robot 1: no RobotStatus for 0.3", 0), 0u)
      << loop.controller().exit_message();
}

TEST(OnlineController, RotatesThePayloadOnTheRobotsTangentsThenTranslates) {
  Loop loop(Replace(kTwoRobots, "goal: [1, 0, 0]", "goal: [1, 0, 0.6]"));
  bool rotated = false;
  for (int i = 0; i < 1500 && !loop.controller().done(); ++i) {
    const OnlineOutputs out = loop.Tick();
    // Robots at (+-0.5, 0) on their tangents head +-pi/2 from the payload's heading.
    if (out.commands.size() == 2 && out.commands[0].mode == msg::RobotMode::kDrive &&
        std::abs(out.commands[0].twist.angular_radps) > 0.05 &&
        std::abs(std::abs(WrapAngle(loop.world().robot_W(1).yaw_rad -
                                    loop.world().payload_W().yaw_rad)) -
                 kPi / 2) < 0.2) {
      rotated = true;
    }
  }
  EXPECT_TRUE(rotated);
  EXPECT_EQ(loop.controller().exit_code(), kExitGoal) << loop.controller().exit_message();
  EXPECT_NEAR(loop.world().payload_W().yaw_rad, 0.6, 0.1);
}

TEST(OnlineController, StatusSaysWhenItsStateBegan) {
  // A reader that matches the planner late hears a later status first; state_since still says
  // when the state began: the tick that entered it, the same on every status of that state.
  Loop loop(kTwoRobots);
  const OnlineOutputs first = loop.Tick();
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning);
  EXPECT_EQ(first.status.state_since_ns, first.status.created_at_ns);
  loop.RunFor(1.0);
  const OnlineOutputs later = loop.Tick();
  EXPECT_EQ(later.status.state_since_ns, first.status.created_at_ns);
  EXPECT_GT(later.status.created_at_ns, first.status.created_at_ns + 900'000'000);
  loop.hidden_bodies = {"r2"};
  const OnlineOutputs hold = loop.Tick();
  EXPECT_EQ(loop.controller().state(), OnlineState::kHold);
  EXPECT_EQ(hold.status.state_since_ns, hold.status.created_at_ns);
  EXPECT_EQ(loop.Tick().status.state_since_ns, hold.status.created_at_ns);
  loop.hidden_bodies.clear();
  const OnlineOutputs again = loop.Tick();
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning);
  EXPECT_EQ(again.status.state_since_ns, again.status.created_at_ns);
  EXPECT_GT(again.status.state_since_ns, hold.status.created_at_ns);
}

TEST(OnlineController, ABodyLostMidMissionHoldsTheTeamNamingIt) {
  Loop loop(kTwoRobots);
  loop.RunFor(1.0);
  loop.hidden_bodies = {"r2"};
  EXPECT_TRUE(AllStop(loop.Tick(), 2));
  EXPECT_EQ(loop.controller().state(), OnlineState::kHold);
  const OnlineOutputs held = loop.Tick();
  EXPECT_EQ(held.status.detail, "hold: mocap body 'r2' is not in the stream");
  loop.hidden_bodies.clear();
  loop.Tick();
  EXPECT_EQ(loop.controller().state(), OnlineState::kRunning);
}

TEST(OnlineController, AbortStopsTheTeamThenEndsWithTheGivenCode) {
  Loop loop(kTwoRobots);
  loop.RunFor(1.0);
  loop.controller().Abort(kExitFailure, "stopped by SIGTERM before the goal");
  EXPECT_TRUE(AllStop(loop.Tick(), 2));
  loop.RunUntilDone(1.0);
  EXPECT_EQ(loop.controller().exit_code(), kExitFailure);
  EXPECT_EQ(loop.controller().exit_message(), "stopped by SIGTERM before the goal");
  loop.controller().Abort(kExitFault, "ignored once done");
  EXPECT_EQ(loop.controller().exit_code(), kExitFailure);
}

TEST(OnlineController, StateNamesAndBadExecutionOptions) {
  EXPECT_STREQ(ToString(OnlineState::kWaitForTeam), "wait_for_team");
  EXPECT_STREQ(ToString(OnlineState::kHold), "hold");
  std::set<std::string> names;
  for (OnlineState s :
       {OnlineState::kWaitForTeam, OnlineState::kCheckFormation, OnlineState::kRunning,
        OnlineState::kHold, OnlineState::kRecover, OnlineState::kGoal, OnlineState::kStopped}) {
    EXPECT_STRNE(ToString(s), "?");
    names.insert(ToString(s));
  }
  EXPECT_EQ(names.size(), 7u);
  ExecutionOptions bad;
  bad.realign_factor = 0.5;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "ExecutionOptions: realign_factor must be >= 1, got 0.500000");
  const TeamConfig config = ParseTeamConfig(kTwoRobots, "team.yaml");
  try {
    OnlineController controller(config, bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), error);
  }
}

}  // namespace
}  // namespace haul::planner
