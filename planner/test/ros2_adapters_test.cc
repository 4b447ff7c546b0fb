#include "haul/planner/ros2_adapters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "haul/common/clock.h"
#include "haul/planner/testing/team_world.h"

namespace haul::planner {
namespace {

constexpr double kTickS = 0.02;
constexpr int64_t kTickNs = 20000000;

const char* kRos2Pair = R"(
payload: {mocap_body: payload}
mocap: {input: ros2, ros_namespace: mocap}
robots:
  - {id: 1, mocap_body: r1, formation: {x_m: 0.5, y_m: 0}, interface: ros2, ros_namespace: tb3_1}
  - {id: 2, mocap_body: r2, formation: {x_m: -0.5, y_m: 0}, interface: ros2, ros_namespace: tb3_2}
planner: {goal: [1, 0, 0], steps: 5, step_time_s: 2, start_timeout_s: 2, goal_tolerance_m: 0.02,
          goal_hold_s: 0.2}
)";

msg::ros2::PoseStamped PoseOf(const msg::MocapRigidBody& b) {
  msg::ros2::PoseStamped p;
  p.header.frame_id = "world";
  p.pose.position = {b.x_m, b.y_m, b.z_m};
  p.pose.orientation = {b.qx, b.qy, b.qz, b.qw};
  return p;
}

msg::ros2::Odometry OdometryOf(const RobotConfig& r, const msg::RobotStatus& s) {
  const Twist2 t = WheelsToTwist({s.left_wheel_radps, s.right_wheel_radps},
                                 {r.wheel_radius_m, r.wheel_separation_m});
  msg::ros2::Odometry o;
  o.header.frame_id = "odom";
  o.child_frame_id = "base_footprint";
  o.pose.pose.position = {s.odom_pose.x_m, s.odom_pose.y_m, 0.0};
  o.pose.pose.orientation = {0.0, 0.0, std::sin(0.5 * s.odom_pose.yaw_rad),
                             std::cos(0.5 * s.odom_pose.yaw_rad)};
  o.twist.twist.linear.x = t.linear_mps;
  o.twist.twist.angular.z = t.angular_radps;
  return o;
}

TEST(TwistForCommand, StopIsZeroAndDriveAndPivotCarryTheirTwist) {
  msg::RobotCommand c;
  c.mode = msg::RobotMode::kDrive;
  c.twist = {0.2, -0.3};
  msg::ros2::Twist t = TwistForCommand(c);
  EXPECT_DOUBLE_EQ(t.linear.x, 0.2);
  EXPECT_DOUBLE_EQ(t.angular.z, -0.3);
  EXPECT_EQ(t.linear.y, 0.0);
  EXPECT_EQ(t.angular.x, 0.0);
  c.mode = msg::RobotMode::kPivot;
  c.twist = {0.0, 0.7};
  EXPECT_DOUBLE_EQ(TwistForCommand(c).angular.z, 0.7);
  c.mode = msg::RobotMode::kStop;
  c.twist = {0.2, 0.7};  // a STOP's twist is not used
  t = TwistForCommand(c);
  EXPECT_EQ(t.linear.x, 0.0);
  EXPECT_EQ(t.angular.z, 0.0);
}

TEST(StatusFromOdometry, GivesWheelSpeedsAndYawAndRejectsBadMessages) {
  RobotConfig r;
  r.id = 4;
  r.wheel_radius_m = 0.05;
  r.wheel_separation_m = 0.2;
  msg::ros2::Odometry o;
  o.header.stamp = {10, 500};
  o.pose.pose.position = {1.0, 2.0, 0.0};
  o.pose.pose.orientation = {0.0, 0.0, std::sin(0.3), std::cos(0.3)};  // yaw 0.6
  o.twist.twist.linear.x = 0.1;
  o.twist.twist.angular.z = 1.0;
  msg::RobotStatus s;
  ASSERT_EQ(StatusFromOdometry(r, o, &s), "");
  EXPECT_EQ(s.robot_id, 4u);
  EXPECT_EQ(s.state, msg::AgentState::kActive);
  EXPECT_EQ(s.fault_bits, 0u);
  EXPECT_EQ(s.created_at_ns, 10000000500);
  EXPECT_NEAR(s.left_wheel_radps, (0.1 - 1.0 * 0.1) / 0.05, 1e-12);
  EXPECT_NEAR(s.right_wheel_radps, (0.1 + 1.0 * 0.1) / 0.05, 1e-12);
  EXPECT_NEAR(s.odom_pose.yaw_rad, 0.6, 1e-12);
  EXPECT_EQ(msg::CheckRobotStatus(s), "");

  msg::RobotStatus untouched;
  untouched.robot_id = 99;
  o.twist.twist.linear.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(StatusFromOdometry(r, o, &untouched), "twist.twist.linear is not finite");
  EXPECT_EQ(untouched.robot_id, 99u);
}

TEST(FollowCheck, TripsOnlyWhenABaseIgnoresItsCommandsForTheWindow) {
  constexpr int64_t kMsNs = 1000000;
  FollowCheck check;
  int64_t t = 0;
  // Following: odometry moves with the commands (even lagging, at a fifth of the speed).
  for (; t < 3000 * kMsNs; t += 20 * kMsNs) {
    check.OnCommand({0.2, 0.0}, t);
    check.OnOdometry({0.05, 0.0}, t + 10 * kMsNs);
  }
  EXPECT_FALSE(check.NotFollowing(t));
  // A pivot followed on the angular axis alone.
  for (int i = 0; i < 150; ++i, t += 20 * kMsNs) {
    check.OnCommand({0.0, 0.8}, t);
    check.OnOdometry({0.0, 0.5}, t);
  }
  EXPECT_FALSE(check.NotFollowing(t));
  // Stuck: commanded, not moving (or turning the wrong way). Not yet at 1.9 s, at 2 s.
  const int64_t stuck_at = t;
  for (; t - stuck_at < 1900 * kMsNs; t += 20 * kMsNs) {
    check.OnCommand({0.0, 0.8}, t);
    check.OnOdometry({0.0, -0.3}, t);
  }
  EXPECT_FALSE(check.NotFollowing(t));
  for (; t - stuck_at <= 2000 * kMsNs; t += 20 * kMsNs) check.OnCommand({0.0, 0.8}, t);
  EXPECT_TRUE(check.NotFollowing(t));
  // STOP asks nothing: no longer a problem; nor once it follows again.
  check.OnCommand({0.0, 0.0}, t);
  EXPECT_FALSE(check.NotFollowing(t + 5000 * kMsNs));
  check.OnCommand({0.1, 0.0}, t);
  check.OnOdometry({0.1, 0.0}, t);
  EXPECT_FALSE(check.NotFollowing(t + 5000 * kMsNs));
}

TEST(PoseAssembler, BuildsAFrameAndAgesEachBodyOnItsOwn) {
  PoseAssembler poses({"payload", "r1", "r2"});
  EXPECT_FALSE(poses.Snapshot(0, 0.1).has_frame);
  msg::MocapRigidBody b;
  b.x_m = 1.0;
  b.qw = 1.0;
  std::string problem;
  ASSERT_TRUE(poses.Add(0, PoseOf(b), 1000, &problem));
  ASSERT_TRUE(poses.Add(1, PoseOf(b), 2000, &problem));
  MocapInput in = poses.Snapshot(3000, 0.1);
  ASSERT_TRUE(in.has_frame);
  EXPECT_EQ(in.received_ns, 2000);
  EXPECT_EQ(in.frame.frame_number, 2u);
  ASSERT_EQ(in.frame.bodies.size(), 2u);  // r2 never heard of: not in the frame
  EXPECT_EQ(in.frame.bodies[1].name, "r1");
  EXPECT_TRUE(in.frame.bodies[1].tracking_valid);
  EXPECT_DOUBLE_EQ(in.frame.bodies[1].x_m, 1.0);

  // The payload's topic falls silent: it is not tracked, though the frame is fresh.
  ASSERT_TRUE(poses.Add(1, PoseOf(b), 200000000, &problem));
  in = poses.Snapshot(200000000, 0.1);
  EXPECT_FALSE(in.frame.bodies[0].tracking_valid);
  EXPECT_TRUE(in.frame.bodies[1].tracking_valid);
  EXPECT_EQ(in.received_ns, 200000000);
}

TEST(PoseAssembler, RejectsAnUnusablePoseNamingTheBody) {
  PoseAssembler poses({"payload", "r1"});
  msg::MocapRigidBody b;
  b.qw = 1.0;
  std::string problem;
  ASSERT_TRUE(poses.Add(1, PoseOf(b), 1000, &problem));
  b.qw = 0.7;  // not unit length
  EXPECT_FALSE(poses.Add(1, PoseOf(b), 2000, &problem));
  EXPECT_EQ(problem,
            "PoseStamped of mocap body 'r1': pose.orientation is not a unit quaternion (norm "
            "0.700)");
  b.qw = 1.0;
  b.y_m = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(poses.Add(1, PoseOf(b), 3000, &problem));
  EXPECT_EQ(problem, "PoseStamped of mocap body 'r1': pose.position is not finite");
  EXPECT_FALSE(poses.Add(2, PoseOf(b), 3000, &problem));
  EXPECT_EQ(poses.rejected(), 3u);
  EXPECT_EQ(poses.accepted(), 1u);
  const MocapInput in = poses.Snapshot(3000, 0.1);
  EXPECT_EQ(in.received_ns, 1000);  // the last good pose, ageing
  EXPECT_DOUBLE_EQ(in.frame.bodies[0].qw, 1.0);
}

// The controller with a team of two ROS 2 robots, everything through the adapters: poses as
// PoseStamped per body, status as Odometry, commands as the Twist a base would get (a base
// drives its twist until its own cmd_vel timeout).
class Ros2Loop {
 public:
  Ros2Loop()
      : config_(ParseTeamConfig(kRos2Pair, "team.yaml")),
        controller_(config_),
        world_(config_, {0.0, 0.0, 0.0}),
        poses_({"payload", "r1", "r2"}) {}

  std::vector<msg::ros2::Twist> Tick() {
    const int64_t mono = mono_.NowNs();
    for (const msg::MocapRigidBody& b : world_.Frame(mono).bodies) {
      const size_t index = b.name == "payload" ? 0 : (b.name == "r1" ? 1 : 2);
      std::string problem;
      EXPECT_TRUE(poses_.Add(index, PoseOf(b), mono, &problem)) << problem;
    }
    in_.mocap = poses_.Snapshot(mono, config_.planner.mocap_timeout_s);
    for (const RobotConfig& r : config_.robots) {
      if (silent.count(r.id)) continue;  // its last status stays, ageing
      msg::RobotStatus s;
      EXPECT_EQ(StatusFromOdometry(r, OdometryOf(r, world_.Status(r.id, wall_.NowNs())), &s), "");
      // As haul-planner marks them (team_io.cc).
      if (unheard.count(r.id)) s.state = msg::AgentState::kStarting;
      follow_[r.id].OnOdometry(stuck.count(r.id) ? Twist2{} : driving_[r.id], mono);
      if (follow_[r.id].NotFollowing(mono)) s.state = msg::AgentState::kFault;
      in_.statuses[r.id] = {s, mono};
    }
    const OnlineOutputs out = controller_.Tick({mono, wall_.NowNs()}, in_);
    std::vector<msg::ros2::Twist> twists;
    for (const msg::RobotCommand& c : out.commands) {
      twists.push_back(TwistForCommand(c));
      msg::RobotCommand base;  // what the base does with the twist
      base.robot_id = c.robot_id;
      base.sequence_number = ++sequence_;
      base.created_at_ns = wall_.NowNs();
      base.expires_ns = wall_.NowNs() + 250000000;
      base.mode = msg::RobotMode::kDrive;
      base.twist = {twists.back().linear.x, twists.back().angular.z};
      follow_[c.robot_id].OnCommand(base.twist, mono);
      driving_[c.robot_id] = base.twist;
      if (stuck.count(c.robot_id)) world_.Freeze(c.robot_id);
      world_.Apply(base, wall_.NowNs());
    }
    mono_.AdvanceNs(kTickNs);
    wall_.AdvanceNs(kTickNs);
    world_.Step(kTickS, wall_.NowNs());
    return twists;
  }

  OnlineController& controller() { return controller_; }
  testing::TeamWorld& world() { return world_; }
  std::set<uint32_t> silent;   // no more Odometry
  std::set<uint32_t> unheard;  // nothing subscribes its cmd_vel
  std::set<uint32_t> stuck;    // its base stopped driving, its Odometry goes on

 private:
  TeamConfig config_;
  OnlineController controller_;
  testing::TeamWorld world_;
  PoseAssembler poses_;
  OnlineInputs in_;
  std::map<uint32_t, FollowCheck> follow_;
  std::map<uint32_t, Twist2> driving_;  // what each (kinematic, instant) base drives
  ManualClock mono_{1000000000};
  ManualClock wall_{1700000000000000000};
  uint64_t sequence_ = 0;
};

TEST(Ros2Team, ReachesTheGoalOnTwistsAndStreamsZeroTwistsForTheHoldTime) {
  Ros2Loop loop;
  int ticks = 0;
  int zero_streak = 0;  // ticks of zero twists to every robot before the silence
  bool moved = false;
  while (!loop.controller().done() && ticks < 3000) {
    const std::vector<msg::ros2::Twist> twists = loop.Tick();
    if (twists.empty()) break;
    const bool all_zero = std::all_of(twists.begin(), twists.end(), [](const auto& t) {
      return t.linear.x == 0.0 && t.angular.z == 0.0;
    });
    moved = moved || !all_zero;
    zero_streak = all_zero ? zero_streak + 1 : 0;
    ++ticks;
  }
  EXPECT_TRUE(moved);
  EXPECT_GT(ticks * kTickS, 2.0);  // a 1 m mission, not a shortcut
  ASSERT_TRUE(loop.controller().done());
  EXPECT_EQ(loop.controller().exit_code(), kExitGoal) << loop.controller().exit_message();
  EXPECT_LT(Distance(Position(loop.world().payload_W()), {1.0, 0.0}), 0.03);
  EXPECT_GE(zero_streak, static_cast<int>(0.2 / kTickS) - 1);  // goal_hold_s of zero twists
  EXPECT_TRUE(loop.Tick().empty());                            // then silence
}

TEST(Ros2Team, DoesNotStartWhileARobotCannotHearItsCmdVel) {
  Ros2Loop loop;
  loop.unheard.insert(2);
  for (int i = 0; i < 200 && !loop.controller().done(); ++i) {
    for (const msg::ros2::Twist& t : loop.Tick()) {
      EXPECT_EQ(t.linear.x, 0.0);
      EXPECT_EQ(t.angular.z, 0.0);
    }
  }
  ASSERT_TRUE(loop.controller().done());  // start_timeout_s 2
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
  EXPECT_NE(loop.controller().exit_message().find(
                "robot 2: nothing subscribes rt/tb3_2/cmd_vel yet (is its ROS 2 base driver "
                "running?"),
            std::string::npos)
      << loop.controller().exit_message();
}

TEST(Ros2Team, ABaseThatStopsFollowingItsCmdVelStopsTheTeam) {
  Ros2Loop loop;
  for (int i = 0; i < 100; ++i) loop.Tick();  // 2 s: running
  ASSERT_EQ(loop.controller().state(), OnlineState::kRunning);
  loop.stuck.insert(1);
  int ticks = 0;
  while (!loop.controller().done() && ticks < 500) {
    loop.Tick();
    ++ticks;
  }
  ASSERT_TRUE(loop.controller().done());
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
  EXPECT_EQ(loop.controller().exit_message(),
            "robot lost: robot 1: its ROS 2 base does not follow rt/tb3_1/cmd_vel (its odometry "
            "has not moved as commanded for 2.0 s)");
  // About the window after it stuck, plus goal_hold_s of zero twists.
  EXPECT_GE(ticks * kTickS, FollowCheck::kFollowWindowS);
  EXPECT_LE(ticks * kTickS, FollowCheck::kFollowWindowS + 0.2 + 0.5);
}

TEST(Ros2Team, SilentOdometryStopsTheTeamNamingTheTopic) {
  Ros2Loop loop;
  for (int i = 0; i < 100; ++i) loop.Tick();  // 2 s: running
  ASSERT_EQ(loop.controller().state(), OnlineState::kRunning);
  loop.silent.insert(2);
  std::vector<std::vector<msg::ros2::Twist>> after;
  for (int i = 0; i < 40 && !loop.controller().done(); ++i) after.push_back(loop.Tick());
  ASSERT_TRUE(loop.controller().done());
  EXPECT_EQ(loop.controller().exit_code(), kExitFault);
  EXPECT_NE(loop.controller().exit_message().find("robot 2: no Odometry on rt/tb3_2/odom for "),
            std::string::npos)
      << loop.controller().exit_message();
  // From the loss on: zero twists to both robots, then nothing.
  size_t first_zero = after.size();
  for (size_t k = 0; k < after.size(); ++k) {
    if (after[k].size() == 2 && after[k][0].linear.x == 0.0 && after[k][0].angular.z == 0.0 &&
        after[k][1].linear.x == 0.0 && after[k][1].angular.z == 0.0) {
      first_zero = std::min(first_zero, k);
    }
  }
  ASSERT_LT(first_zero, after.size());
  EXPECT_LE(first_zero * kTickS, 0.3 + 2 * kTickS);  // within robot_status_timeout_s + a tick
  for (size_t k = first_zero; k < after.size(); ++k) {
    for (const msg::ros2::Twist& t : after[k]) {
      EXPECT_EQ(t.linear.x, 0.0) << k;
      EXPECT_EQ(t.angular.z, 0.0) << k;
    }
  }
}

}  // namespace
}  // namespace haul::planner
