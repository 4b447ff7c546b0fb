#include "haul/idl/ros2_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace haul::msg::ros2 {
namespace {

PoseStamped GoodPose() {
  PoseStamped p;
  p.header.stamp = {1700000000, 5};
  p.header.frame_id = "world";
  p.pose.position = {1.0, 2.0, 0.1};
  p.pose.orientation = {0.0, 0.0, std::sin(0.25), std::cos(0.25)};
  return p;
}

TEST(Ros2Names, TopicsCarryTheRtPrefixAndTheNamespace) {
  EXPECT_EQ(CmdVelTopic("tb3_1"), "rt/tb3_1/cmd_vel");
  EXPECT_EQ(OdomTopic("lab/tb3_2"), "rt/lab/tb3_2/odom");
  EXPECT_EQ(PoseTopic("vrpn", "payload"), "rt/vrpn/payload/pose");
  EXPECT_EQ(PoseTopic("", "robot1"), "rt/robot1/pose");
  EXPECT_STREQ(kTwistTypeName, "geometry_msgs::msg::dds_::Twist_");
}

TEST(Ros2Time, RoundTripsNanosecondsIncludingBeforeTheEpoch) {
  for (int64_t ns :
       {int64_t{0}, int64_t{1}, int64_t{1700000000123456789}, int64_t{-1}, int64_t{-1500000000}}) {
    const Time t = TimeFromNs(ns);
    EXPECT_LT(t.nanosec, 1000000000u);
    EXPECT_EQ(NsFromTime(t), ns);
  }
  EXPECT_EQ(TimeFromNs(-1).sec, -1);
  EXPECT_EQ(TimeFromNs(-1).nanosec, 999999999u);
}

TEST(Ros2Checks, AcceptAGoodPoseAndNameWhatIsWrongWithABadOne) {
  EXPECT_EQ(CheckPoseStamped(GoodPose()), "");
  PoseStamped p = GoodPose();
  p.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckPoseStamped(p), "pose.position is not finite");
  p = GoodPose();
  p.pose.position.x = 5000.0;
  EXPECT_EQ(CheckPoseStamped(p),
            "pose.position (5000.000, 2.000, 0.100) is out of range (limit 1000.000)");
  p = GoodPose();
  p.pose.orientation = {0.0, 0.0, 0.0, 0.5};
  EXPECT_EQ(CheckPoseStamped(p), "pose.orientation is not a unit quaternion (norm 0.500)");
  p.pose.orientation = {0.0, 0.0, 0.0, 0.0};  // ROS's "no orientation"
  EXPECT_EQ(CheckPoseStamped(p), "pose.orientation is not a unit quaternion (norm 0.000)");
  p = GoodPose();
  p.pose.orientation.w = std::numeric_limits<double>::infinity();
  EXPECT_EQ(CheckPoseStamped(p), "pose.orientation is not finite");
  p = GoodPose();
  p.header.stamp.nanosec = 1000000000u;
  EXPECT_EQ(CheckPoseStamped(p), "header.stamp.nanosec 1000000000 >= 1e9");
}

TEST(Ros2Checks, OdometryAndTwistAreCheckedFieldByField) {
  Odometry o;
  o.pose.pose = GoodPose().pose;
  o.twist.twist.linear.x = 0.2;
  EXPECT_EQ(CheckOdometry(o), "");
  o.twist.twist.angular.z = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckOdometry(o), "twist.twist.angular is not finite");
  o.twist.twist.angular.z = 0.0;
  o.pose.pose.orientation.w = 2.0;
  EXPECT_EQ(CheckOdometry(o).rfind("pose.pose.orientation is not a unit quaternion", 0), 0u);
  Twist t;
  EXPECT_EQ(CheckTwist(t), "");
  t.linear.x = -250.0;
  EXPECT_EQ(CheckTwist(t), "twist.linear (-250.000, 0.000, 0.000) is out of range (limit 100.000)");
}

}  // namespace
}  // namespace haul::msg::ros2
