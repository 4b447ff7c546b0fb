// The simulated ROS 2 base on a ManualClock and an in-memory bus, with two simulated ODrive axes.
#include "haul/sim/ros2_base.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "haul/can/odrive_can_simple.h"
#include "haul/sim/odrive_axis_sim.h"

namespace haul::sim {
namespace {

namespace od = can::odrive;
constexpr int64_t kMs = 1000000;

RobotConfig Robot() {
  RobotConfig r;
  r.id = 3;
  r.interface = RobotInterface::kRos2;
  r.ros_namespace = "tb3_3";
  r.can.left_node_id = 5;
  r.can.right_node_id = 6;
  return r;  // TurtleBot3 limits: 0.26 m/s, 1.82 rad/s; cmd_timeout_s 0.25, stop ramp 0.25 s
}

od::AxisSimOptions Axis(uint32_t node) {
  od::AxisSimOptions o;
  o.node_id = node;
  o.vel_ramp_rev_s2 = 0.0;
  return o;
}

class Ros2BaseTest : public ::testing::Test {
 protected:
  Ros2BaseTest()
      : robot_(Robot()),
        wall_(1800000000LL * 1000000000LL),
        base_bus_(hub_.Connect({Ros2Base::ReceiveFilters(robot_), true, 0})),
        peer_bus_(hub_.Connect()),
        base_(robot_, *base_bus_, wall_),
        axes_{od::AxisSim(Axis(5)), od::AxisSim(Axis(6))} {}

  void Tick() {
    now_ += 20 * kMs;
    wall_.AdvanceNs(20 * kMs);
    std::vector<can::CanFrame> feedback;
    for (auto& a : axes_) a.Advance(now_, &feedback);
    for (const auto& f : feedback) peer_bus_->Send(f);
    can::CanFrame f;
    while (base_bus_->Receive(&f, 0) == can::ReceiveResult::kFrame) base_.OnFrame(f, now_);
    base_.Step(now_);
    while (peer_bus_->Receive(&f, 0) == can::ReceiveResult::kFrame) {
      for (auto& a : axes_) a.Handle(f);
    }
  }
  void Drive(double v, double w, double s) {
    msg::ros2::Twist t;
    t.linear.x = v;
    t.angular.z = w;
    for (int i = 0; i < static_cast<int>(std::lround(s / 0.02)); ++i) {
      base_.OnTwist(t, now_);
      Tick();
    }
  }
  void Idle(double s) {
    for (int i = 0; i < static_cast<int>(std::lround(s / 0.02)); ++i) Tick();
  }
  void StartAndWaitReady() {
    base_.Start(now_);
    Idle(0.2);
    ASSERT_TRUE(base_.ready());
  }
  // Motor setpoints as wheel speeds (rad/s, forward positive).
  double Wheel(int i) const {
    const int dir = i == 0 ? robot_.left_direction : robot_.right_direction;
    return axes_[i].input_vel_rev_s() * 2.0 * M_PI / robot_.gear_ratio * dir;
  }

  RobotConfig robot_;
  ManualClock wall_;
  int64_t now_ = 1000 * kMs;
  can::MemoryCanHub hub_;
  std::unique_ptr<can::CanBus> base_bus_;
  std::unique_ptr<can::CanBus> peer_bus_;
  Ros2Base base_;
  od::AxisSim axes_[2];
};

TEST_F(Ros2BaseTest, DrivesTheWheelsAndReportsOdometry) {
  StartAndWaitReady();
  Drive(0.1, 0.0, 2.0);
  EXPECT_NEAR(Wheel(0), 0.1 / robot_.wheel_radius_m, 1e-3);
  EXPECT_NEAR(Wheel(1), 0.1 / robot_.wheel_radius_m, 1e-3);
  const msg::ros2::Odometry o = base_.Odometry(now_);
  EXPECT_EQ(msg::ros2::CheckOdometry(o), "");
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_footprint");
  EXPECT_NEAR(o.twist.twist.linear.x, 0.1, 2e-3);
  EXPECT_NEAR(o.pose.pose.position.x, 0.2, 0.03);  // 2 s at 0.1 m/s, less the wheel ramp-up
  EXPECT_NEAR(o.pose.pose.position.y, 0.0, 1e-6);
  EXPECT_EQ(msg::ros2::NsFromTime(o.header.stamp), wall_.NowNs());
}

TEST_F(Ros2BaseTest, StopsByItselfWhenCmdVelStops) {
  StartAndWaitReady();
  Drive(0.2, 0.5, 1.0);
  ASSERT_GT(std::abs(Wheel(0)), 1.0);
  // No twist for cmd_timeout_s: the wheels ramp to zero within stop_ramp_s.
  Idle(robot_.cmd_timeout_s + robot_.agent.stop_ramp_s + 0.06);
  EXPECT_EQ(Wheel(0), 0.0);
  EXPECT_EQ(Wheel(1), 0.0);
}

TEST_F(Ros2BaseTest, ZeroTwistStopsAtOnce) {
  StartAndWaitReady();
  Drive(0.2, 0.0, 1.0);
  Drive(0.0, 0.0, 0.3);  // the agent's acceleration limit (40 rad/s^2) takes ~0.15 s
  EXPECT_EQ(Wheel(0), 0.0);
  EXPECT_EQ(Wheel(1), 0.0);
}

TEST_F(Ros2BaseTest, ClampsTooFastTwistsAndDropsNonFiniteOnes) {
  StartAndWaitReady();
  Drive(5.0, 0.0, 1.0);  // far above max_linear_mps 0.26
  EXPECT_NEAR(Wheel(0), robot_.max_linear_mps / robot_.wheel_radius_m, 1e-3);
  Ros2BaseCounters c = base_.counters();
  EXPECT_EQ(c.clamped, c.twists);
  EXPECT_EQ(c.rejected, 0u);
  msg::ros2::Twist bad;
  bad.linear.x = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 5; ++i) {
    base_.OnTwist(bad, now_);
    Tick();
  }
  c = base_.counters();
  EXPECT_EQ(c.rejected, 5u);
  const std::vector<std::string> log = base_.TakeLog();
  bool named = false;
  for (const std::string& line : log) {
    named = named || line.find("cmd_vel dropped: twist.linear is not finite") != std::string::npos;
  }
  EXPECT_TRUE(named);
  EXPECT_TRUE(std::isfinite(Wheel(0)));
  // A stream of NaN twists is a stale command stream: the wheels stop.
  for (int i = 0; i < 40; ++i) {
    base_.OnTwist(bad, now_);
    Tick();
  }
  EXPECT_EQ(Wheel(0), 0.0);
}

}  // namespace
}  // namespace haul::sim
