// In-process round trips of every message through Fast DDS, with haul's XML profiles loaded.
#include "haul/idl/topics.h"

#include <gtest/gtest.h>

#include "haul/idl/ros2_messages.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace haul::msg {
namespace {

dds::ParticipantOptions Options() {
  dds::ParticipantOptions o;
  o.profiles_file = HAUL_DDS_PROFILES_FILE;
  // A domain of its own so a concurrently running test cannot interfere.
  o.domain_id = 17;
  return o;
}

template <class M>
class Inbox {
 public:
  void Put(const M& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.push_back(m);
    cv_.notify_all();
  }
  // Waits until `count` messages arrived or the timeout passed.
  std::vector<M> WaitFor(size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return items_.size() >= count; });
    return items_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<M> items_;
};

template <class Pub, class Sub>
bool WaitForMatch(const Pub& pub, const Sub& sub) {
  for (int i = 0; i < 200; ++i) {
    if (pub.MatchedReaders() > 0 && sub.MatchedWriters() > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(Topics, ProfilesFromTheXmlFileAreApplied) {
  dds::Participant participant(Options());
  Publisher<RobotCommand> commands(participant, {RobotCommandTopic(1)});
  EXPECT_EQ(commands.QosSummary(),
            "best_effort, keep_last 1, deadline 0.1 s, liveliness manual_by_topic lease 0.5 s");
  Subscriber<MocapFrame> mocap(participant, [](const MocapFrame&) {});
  EXPECT_EQ(mocap.QosSummary(),
            "best_effort, keep_last 1, deadline 0.05 s, liveliness manual_by_topic lease 0.25 s");
}

TEST(Topics, RobotCommandArrivesFieldForField) {
  dds::Participant a(Options()), b(Options());
  Inbox<RobotCommand> inbox;
  Subscriber<RobotCommand> sub(b, [&](const RobotCommand& c) { inbox.Put(c); },
                               {RobotCommandTopic(4)});
  Publisher<RobotCommand> pub(a, {RobotCommandTopic(4)});
  ASSERT_TRUE(WaitForMatch(pub, sub));
  RobotCommand c;
  c.robot_id = 4;
  c.sequence_number = 99;
  c.created_at_ns = 123456789;
  c.mode = RobotMode::kPivot;
  c.twist = {0.0, -0.7};
  c.target_heading_rad = 1.25;
  c.expires_ns = 223456789;
  c.source_frame_number = 4242;
  c.latency = {11, 22, 33, 44, 55};
  // Best effort: publish until one arrives.
  for (int i = 0; i < 50 && inbox.WaitFor(1, std::chrono::milliseconds(20)).empty(); ++i) {
    ASSERT_TRUE(pub.Publish(c));
  }
  const auto got = inbox.WaitFor(1, std::chrono::seconds(5));
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got[0].robot_id, 4u);
  EXPECT_EQ(got[0].sequence_number, 99u);
  EXPECT_EQ(got[0].created_at_ns, 123456789);
  EXPECT_EQ(got[0].mode, RobotMode::kPivot);
  EXPECT_DOUBLE_EQ(got[0].twist.angular_radps, -0.7);
  EXPECT_DOUBLE_EQ(got[0].target_heading_rad, 1.25);
  EXPECT_EQ(got[0].expires_ns, 223456789);
  EXPECT_EQ(got[0].source_frame_number, 4242u);
  EXPECT_EQ(got[0].latency.frame_received_ns, 11);
  EXPECT_EQ(got[0].latency.frame_written_ns, 22);
  EXPECT_EQ(got[0].latency.planner_received_ns, 33);
  EXPECT_EQ(got[0].latency.tick_start_ns, 44);
  EXPECT_EQ(got[0].latency.command_written_ns, 55);
}

TEST(Topics, MocapFrameAndPlanStatusCarryTheirSequences) {
  dds::Participant a(Options()), b(Options());
  Inbox<MocapFrame> frames;
  Inbox<PlanStatus> plans;
  Subscriber<MocapFrame> frame_sub(b, [&](const MocapFrame& f) { frames.Put(f); });
  Subscriber<PlanStatus> plan_sub(b, [&](const PlanStatus& p) { plans.Put(p); });
  Publisher<MocapFrame> frame_pub(a);
  Publisher<PlanStatus> plan_pub(a);
  ASSERT_TRUE(WaitForMatch(frame_pub, frame_sub));
  ASSERT_TRUE(WaitForMatch(plan_pub, plan_sub));

  MocapFrame f;
  f.frame_number = 7;
  f.received_time_ns = 1'700'000'000'000'001'000;
  f.written_time_ns = 1'700'000'000'000'002'000;
  f.bodies.push_back({1, "payload", 1.0, 2.0, 0.1, 0.0, 0.0, 0.7071, 0.7071, 0.0005, true});
  f.bodies.push_back({2, "robot1", -1.0, 0.5, 0.1, 0.0, 0.0, 0.0, 1.0, 0.001, false});
  PlanStatus p;
  p.step = 3;
  p.total_steps = 20;
  p.horizon_poses = {{0, 0, 0}, {0.45, 0.1, 0.2}};
  p.termination = PlanTermination::kConverged;
  p.detail = "ok";
  p.mocap_frame_number = 77;
  p.planner_started_at_ns = 1'700'000'000'000'000'000;
  p.state_since_ns = 1'700'000'001'500'000'000;
  // Best effort: publish until one arrives.
  for (int i = 0; i < 50 && frames.WaitFor(1, std::chrono::milliseconds(20)).empty(); ++i) {
    frame_pub.Publish(f);
  }
  plan_pub.Publish(p);
  const auto got_frames = frames.WaitFor(1, std::chrono::seconds(5));
  const auto got_plans = plans.WaitFor(1, std::chrono::seconds(5));
  ASSERT_FALSE(got_frames.empty());
  ASSERT_EQ(got_frames[0].bodies.size(), 2u);
  EXPECT_EQ(got_frames[0].bodies[0].name, "payload");
  EXPECT_DOUBLE_EQ(got_frames[0].bodies[0].qz, 0.7071);
  EXPECT_TRUE(got_frames[0].bodies[0].tracking_valid);
  EXPECT_FALSE(got_frames[0].bodies[1].tracking_valid);
  EXPECT_EQ(got_frames[0].received_time_ns, 1'700'000'000'000'001'000);
  EXPECT_EQ(got_frames[0].written_time_ns, 1'700'000'000'000'002'000);
  ASSERT_EQ(got_plans.size(), 1u);
  ASSERT_EQ(got_plans[0].horizon_poses.size(), 2u);
  EXPECT_DOUBLE_EQ(got_plans[0].horizon_poses[1].yaw_rad, 0.2);
  EXPECT_EQ(got_plans[0].termination, PlanTermination::kConverged);
  EXPECT_EQ(got_plans[0].detail, "ok");
  EXPECT_EQ(got_plans[0].mocap_frame_number, 77u);
  EXPECT_EQ(got_plans[0].planner_started_at_ns, 1'700'000'000'000'000'000);
  EXPECT_EQ(got_plans[0].state_since_ns, 1'700'000'001'500'000'000);
}

TEST(Topics, CommandsAndStatusesHaveOneTopicPerRobot) {
  EXPECT_EQ(RobotCommandTopic(3), "haul/robot/3/command");
  EXPECT_EQ(RobotStatusTopic(12), "haul/robot/12/status");
  dds::Participant p(Options());
  try {
    Publisher<RobotCommand> pub(p);
    FAIL() << "expected an error";
  } catch (const dds::DdsError& e) {
    EXPECT_STREQ(e.what(),
                 "RobotCommand has one topic per robot: give its topic "
                 "(haul::msg::RobotCommandTopic(robot_id)) in TopicOptions");
  }
  EXPECT_THROW(Subscriber<RobotStatus>(p, [](const RobotStatus&) {}), dds::DdsError);
}

// The planner's one writer per robot: each robot's reader gets its own commands only.
TEST(Topics, TeamCommandPublisherSendsEachCommandOnItsRobotsTopic) {
  dds::Participant a(Options()), b(Options());
  Inbox<RobotCommand> one, two;
  Subscriber<RobotCommand> sub1(b, [&](const RobotCommand& c) { one.Put(c); },
                                {RobotCommandTopic(1)});
  Subscriber<RobotCommand> sub2(b, [&](const RobotCommand& c) { two.Put(c); },
                                {RobotCommandTopic(2)});
  TeamCommandPublisher team(a, {1, 2});
  for (int i = 0; i < 200 && (team.MatchedReaders(1) == 0 || team.MatchedReaders(2) == 0); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(team.MatchedReaders(1), 1);
  ASSERT_EQ(team.MatchedReaders(2), 1);
  EXPECT_EQ(team.MatchedReaders(9), 0);
  RobotCommand c;
  c.robot_id = 9;
  EXPECT_FALSE(team.Publish(c)) << "robot 9 is not in the team";
  for (int i = 0; i < 50 && (one.WaitFor(1, std::chrono::milliseconds(20)).empty() ||
                             two.WaitFor(1, std::chrono::milliseconds(1)).empty());
       ++i) {
    c.robot_id = 1;
    ASSERT_TRUE(team.Publish(c));
    c.robot_id = 2;
    ASSERT_TRUE(team.Publish(c));
  }
  const auto got1 = one.WaitFor(1, std::chrono::seconds(5));
  const auto got2 = two.WaitFor(1, std::chrono::seconds(5));
  ASSERT_FALSE(got1.empty());
  ASSERT_FALSE(got2.empty());
  for (const RobotCommand& g : got1) EXPECT_EQ(g.robot_id, 1u);
  for (const RobotCommand& g : got2) EXPECT_EQ(g.robot_id, 2u);
}

// A status on robot 2's topic that says it is robot 1 is a robot speaking for another.
TEST(Topics, TeamStatusSubscriberDropsAStatusNamingAnotherRobot) {
  dds::Participant a(Options()), b(Options());
  Inbox<RobotStatus> inbox;
  TeamStatusSubscriber team(b, {1, 2}, [&](const RobotStatus& s) { inbox.Put(s); });
  Publisher<RobotStatus> robot2(a, {RobotStatusTopic(2)});
  for (int i = 0; i < 200 && team.MatchedWriters(2) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(team.MatchedWriters(2), 1);
  EXPECT_EQ(team.MatchedWriters(1), 0);
  RobotStatus s;
  for (int i = 0; i < 50 && team.MisaddressedSamples() == 0; ++i) {
    s.robot_id = 1;
    robot2.Publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GT(team.MisaddressedSamples(), 0u);
  s.commands = {7, 6, 5, 4, 3, 2};  // the counts travel field for field
  for (int i = 0; i < 50 && inbox.WaitFor(1, std::chrono::milliseconds(20)).empty(); ++i) {
    s.robot_id = 2;
    robot2.Publish(s);
  }
  const auto got = inbox.WaitFor(1, std::chrono::seconds(5));
  ASSERT_FALSE(got.empty());
  for (const RobotStatus& g : got) {
    EXPECT_EQ(g.robot_id, 2u);
    EXPECT_EQ(g.commands.accepted, 7u);
    EXPECT_EQ(g.commands.malformed, 6u);
    EXPECT_EQ(g.commands.out_of_range, 5u);
    EXPECT_EQ(g.commands.expired, 4u);
    EXPECT_EQ(g.commands.out_of_sequence, 3u);
    EXPECT_EQ(g.commands.other_robot, 2u);
  }
}

TEST(Participant, MissingProfilesFileIsNamed) {
  dds::ParticipantOptions o = Options();
  o.profiles_file = "/nonexistent/haul_profiles.xml";
  try {
    dds::Participant p(o);
    FAIL() << "expected an error";
  } catch (const dds::DdsError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/haul_profiles.xml: cannot open DDS profiles file");
  }
}

TEST(Participant, UnknownQosProfileIsNamed) {
  dds::Participant p(Options());
  try {
    Publisher<RobotCommand> pub(p, TopicOptions{RobotCommandTopic(1), "no_such_profile"});
    FAIL() << "expected an error";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("from profile 'no_such_profile'"), std::string::npos)
        << e.what();
  }
}

TEST(Ros2Topics, NeedATopicNameAndUseRos2Qos) {
  dds::Participant participant(Options());
  try {
    Publisher<ros2::Twist> unnamed(participant);
    FAIL() << "a ROS 2 publisher without a topic name was made";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("a ROS 2 topic needs a name"), std::string::npos)
        << e.what();
  }
  TopicOptions cmd_vel;
  cmd_vel.topic = ros2::CmdVelTopic("tb3_1");
  Publisher<ros2::Twist> twists(participant, cmd_vel);
  EXPECT_EQ(twists.QosSummary().rfind("reliable, keep_last 10, deadline infinite", 0), 0u)
      << twists.QosSummary();
  TopicOptions odom;
  odom.topic = ros2::OdomTopic("tb3_1");
  Subscriber<ros2::Odometry> odometry(
      participant, [](const ros2::Odometry&) {}, odom);
  EXPECT_EQ(odometry.QosSummary().rfind("best_effort, keep_last 5", 0), 0u)
      << odometry.QosSummary();
}

TEST(Ros2Topics, OdometryArrivesFieldForField) {
  dds::Participant a(Options()), b(Options());
  TopicOptions topic;
  topic.topic = "rt/tb3_9/odom";
  Inbox<ros2::Odometry> inbox;
  Subscriber<ros2::Odometry> sub(
      b, [&](const ros2::Odometry& o) { inbox.Put(o); }, topic);
  topic.qos_profile = "ros2_command_writer";  // reliable, as a base driver's odom
  Publisher<ros2::Odometry> pub(a, topic);
  ASSERT_TRUE(WaitForMatch(pub, sub));
  ros2::Odometry o;
  o.header.stamp = {1700000000, 123};
  o.header.frame_id = "odom";
  o.child_frame_id = "base_footprint";
  o.pose.pose.position = {1.5, -2.25, 0.125};
  o.pose.pose.orientation = {0.0, 0.0, 0.6, 0.8};
  o.twist.twist.linear = {0.2, 0.0, 0.0};
  o.twist.twist.angular = {0.0, 0.0, -0.5};
  for (size_t i = 0; i < 36; ++i) {
    o.pose.covariance[i] = static_cast<double>(i);
    o.twist.covariance[i] = -static_cast<double>(i);
  }
  for (int i = 0; i < 50 && inbox.WaitFor(1, std::chrono::milliseconds(20)).empty(); ++i) {
    pub.Publish(o);
  }
  const std::vector<ros2::Odometry> got = inbox.WaitFor(1, std::chrono::milliseconds(100));
  ASSERT_FALSE(got.empty());
  const ros2::Odometry& r = got.front();
  EXPECT_EQ(r.header.stamp.sec, 1700000000);
  EXPECT_EQ(r.header.stamp.nanosec, 123u);
  EXPECT_EQ(r.header.frame_id, "odom");
  EXPECT_EQ(r.child_frame_id, "base_footprint");
  EXPECT_EQ(r.pose.pose.position.y, -2.25);
  EXPECT_EQ(r.pose.pose.orientation.w, 0.8);
  EXPECT_EQ(r.twist.twist.linear.x, 0.2);
  EXPECT_EQ(r.twist.twist.angular.z, -0.5);
  EXPECT_EQ(r.pose.covariance, o.pose.covariance);
  EXPECT_EQ(r.twist.covariance, o.twist.covariance);
}

}  // namespace
}  // namespace haul::msg
