#include "haul/idl/messages.h"

#include <gtest/gtest.h>

#include <cmath>

namespace haul::msg {
namespace {

TEST(MessageEnums, RoundTripThroughTheirNames) {
  for (RobotMode m : {RobotMode::kStop, RobotMode::kPivot, RobotMode::kDrive}) {
    RobotMode back{};
    ASSERT_TRUE(FromString(ToString(m), &back)) << ToString(m);
    EXPECT_EQ(back, m);
  }
  for (AgentState s : {AgentState::kStarting, AgentState::kIdle, AgentState::kActive,
                       AgentState::kFault, AgentState::kStopping}) {
    AgentState back{};
    ASSERT_TRUE(FromString(ToString(s), &back)) << ToString(s);
    EXPECT_EQ(back, s);
  }
  for (uint32_t i = 0; i <= 5; ++i) {
    const auto t = static_cast<PlanTermination>(i);
    PlanTermination back{};
    ASSERT_TRUE(FromString(ToString(t), &back)) << i;
    EXPECT_EQ(back, t);
  }
  RobotMode mode{};
  EXPECT_FALSE(FromString("fly", &mode));
  EXPECT_STREQ(ToString(static_cast<RobotMode>(9)), "unknown");
}

RobotCommand GoodCommand() {
  RobotCommand c;
  c.robot_id = 3;
  c.mode = RobotMode::kDrive;
  c.twist = {0.2, 0.1};
  c.created_at_ns = 1000;
  c.expires_ns = 2000;
  return c;
}

TEST(CheckRobotCommand, AcceptsAWellFormedCommand) {
  EXPECT_EQ(CheckRobotCommand(GoodCommand()), "");
}

TEST(CheckRobotCommand, NamesTheBadField) {
  RobotCommand c = GoodCommand();
  c.twist.linear_mps = std::nan("");
  EXPECT_EQ(CheckRobotCommand(c), "twist.linear_mps is not finite");
  c = GoodCommand();
  c.twist.angular_radps = INFINITY;
  EXPECT_EQ(CheckRobotCommand(c), "twist.angular_radps is not finite");
  c = GoodCommand();
  c.mode = static_cast<RobotMode>(7);
  EXPECT_EQ(CheckRobotCommand(c), "mode 7 is unknown");
  c = GoodCommand();
  c.expires_ns = c.created_at_ns;
  EXPECT_EQ(CheckRobotCommand(c), "expires_ns is not after created_at");
  c = GoodCommand();
  c.mode = RobotMode::kPivot;
  EXPECT_EQ(CheckRobotCommand(c), "pivot command with non-zero twist.linear_mps");
}

TEST(CheckRobotStatus, RejectsUnknownStateAndNaNSpeeds) {
  RobotStatus s;
  EXPECT_EQ(CheckRobotStatus(s), "");
  s.state = static_cast<AgentState>(42);
  EXPECT_EQ(CheckRobotStatus(s), "state 42 is unknown");
  s.state = AgentState::kIdle;
  s.right_wheel_radps = std::nan("");
  EXPECT_EQ(CheckRobotStatus(s), "right_wheel_radps is not finite");
}

}  // namespace
}  // namespace haul::msg
