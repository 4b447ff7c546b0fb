// Per-robot mapping (Eq. 4-5 of the paper) for teams of 1 to 128 robots, wheel kinematics and
// saturation.
#include "haul/planner/formation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace haul::planner {
namespace {

// A team of `count` robots at seeded random offsets (some teams share an offset radius).
std::vector<RobotSpec> RandomTeam(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  std::vector<RobotSpec> team(count);
  for (RobotSpec& r : team) r.offset_P = {coord(rng), coord(rng)};
  return team;
}

class TeamSizes : public ::testing::TestWithParam<int> {};

TEST_P(TeamSizes, TranslationFacesEveryRobotAlongTheTravelAtTheCentroidSpeed) {
  const int count = GetParam();
  const std::vector<double> headings(count, 0.3);
  std::vector<RobotMotion> motions;
  MapTranslation({-0.03, 0.04}, headings, &motions);
  ASSERT_EQ(motions.size(), static_cast<size_t>(count));
  for (const RobotMotion& m : motions) {
    EXPECT_NEAR(m.heading_W_rad, std::atan2(0.04, -0.03), 1e-12);
    EXPECT_NEAR(m.twist.linear_mps, 0.05, 1e-12);
    EXPECT_EQ(m.twist.angular_radps, 0.0);
  }
}

TEST_P(TeamSizes, RotationDrivesEachRobotAlongItsArcAsARigidBody) {
  const int count = GetParam();
  const std::vector<RobotSpec> team = RandomTeam(count, 100 + count);
  for (const double w : {0.07, -0.05}) {
    const double payload_yaw = 2.6;
    std::vector<RobotMotion> motions;
    MapRotation(payload_yaw, w, team, &motions);
    ASSERT_EQ(motions.size(), team.size());
    for (size_t i = 0; i < team.size(); ++i) {
      // A rigid body turning at w about the centroid moves robot i at w x r_i.
      const Vec2 r = Rotate(payload_yaw, team[i].offset_P);
      const Vec2 expected{-w * r.y_m, w * r.x_m};
      const RobotMotion& m = motions[i];
      const Vec2 driven{m.twist.linear_mps * std::cos(m.heading_W_rad),
                        m.twist.linear_mps * std::sin(m.heading_W_rad)};
      EXPECT_NEAR(driven.x_m, expected.x_m, 1e-12) << "robot " << i;
      EXPECT_NEAR(driven.y_m, expected.y_m, 1e-12) << "robot " << i;
      EXPECT_NEAR(m.twist.linear_mps, Norm(team[i].offset_P) * std::abs(w), 1e-12);  // v = l w
      EXPECT_EQ(m.twist.angular_radps, w);
    }
  }
}

TEST_P(TeamSizes, TeamSaturationKeepsEveryWheelWithinItsLimit) {
  const int count = GetParam();
  std::vector<RobotSpec> team = RandomTeam(count, 200 + count);
  std::vector<RobotMotion> motions;
  MapRotation(0.0, 0.9, team, &motions);  // fast enough to saturate the outer robots
  const double factor = TeamSaturationFactor(motions, team);
  EXPECT_GE(factor, 1.0);
  double fastest = 0.0;
  for (size_t i = 0; i < team.size(); ++i) {
    const Twist2 t{motions[i].twist.linear_mps / factor, motions[i].twist.angular_radps / factor};
    const WheelSpeeds w = WheelSpeedsFromTwist(t, team[i]);
    fastest = std::max({fastest, std::abs(w.left_radps) / team[i].max_wheel_speed_radps,
                        std::abs(w.right_radps) / team[i].max_wheel_speed_radps});
  }
  EXPECT_LE(fastest, 1.0 + 1e-12);
  if (factor > 1.0) {
    EXPECT_NEAR(fastest, 1.0, 1e-12);  // the slowest-down is as small as possible
  }
}

INSTANTIATE_TEST_SUITE_P(Formation, TeamSizes, ::testing::Values(1, 2, 3, 4, 7, 128));

TEST(WheelKinematics, TwistRoundTripsThroughWheelSpeeds) {
  RobotSpec robot;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Twist2 t{0.3 * u(rng), 2.0 * u(rng)};
    const Twist2 back = TwistFromWheelSpeeds(WheelSpeedsFromTwist(t, robot), robot);
    EXPECT_NEAR(back.linear_mps, t.linear_mps, 1e-12);
    EXPECT_NEAR(back.angular_radps, t.angular_radps, 1e-12);
  }
  const WheelSpeeds pivot = WheelSpeedsFromTwist({0.0, 1.0}, robot);
  EXPECT_NEAR(pivot.right_radps, 0.5 * robot.wheel_separation_m / robot.wheel_radius_m, 1e-12);
  EXPECT_NEAR(pivot.left_radps, -pivot.right_radps, 1e-12);
}

TEST(WheelKinematics, SaturationKeepsTheRatioOfVAndW) {
  RobotSpec robot;
  robot.max_wheel_speed_radps = 5.0;
  const Twist2 fast{0.5, 1.5};
  const Twist2 limited = SaturateTwist(fast, robot);
  const WheelSpeeds w = WheelSpeedsFromTwist(limited, robot);
  EXPECT_NEAR(std::max(std::abs(w.left_radps), std::abs(w.right_radps)), 5.0, 1e-12);
  EXPECT_NEAR(limited.linear_mps / limited.angular_radps, fast.linear_mps / fast.angular_radps,
              1e-12);
  const Twist2 slow{0.05, 0.1};
  EXPECT_EQ(SaturateTwist(slow, robot).linear_mps, slow.linear_mps);
}

TEST(TeamLimits, AreSetByTheSlowestAndTheOutermostRobot) {
  std::vector<RobotSpec> team(2);
  team[0].offset_P = {0.5, 0.0};
  team[1].offset_P = {0.0, 1.0};
  team[1].max_wheel_speed_radps = 5.0;
  EXPECT_NEAR(TeamMaxSpeed(team), 5.0 * 0.033, 1e-12);
  EXPECT_NEAR(TeamMaxYawRate(team), 5.0 * 0.033 / (1.0 + 0.5 * 0.287), 1e-12);
}

TEST(RobotSpec, ValidationNamesTheField) {
  RobotSpec robot;
  robot.wheel_radius_m = -0.03;
  std::string error;
  EXPECT_FALSE(robot.IsValid("formation[2]", &error));
  EXPECT_EQ(error, "formation[2].wheel_radius_m must be a finite number > 0, got -0.03");
}

}  // namespace
}  // namespace haul::planner
