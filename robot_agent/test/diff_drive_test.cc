#include "haul/robot_agent/diff_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace haul::agent {
namespace {

const DiffDriveGeometry kGeometry{0.033, 0.287};

TEST(DiffDrive, TwistAndWheelsRoundTripAtSeededRandomTwists) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> v(-0.3, 0.3), w(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const Twist2 t{v(rng), w(rng)};
    const Twist2 back = WheelsToTwist(TwistToWheels(t, kGeometry), kGeometry);
    EXPECT_NEAR(back.linear_mps, t.linear_mps, 1e-12);
    EXPECT_NEAR(back.angular_radps, t.angular_radps, 1e-12);
  }
  const WheelSpeeds forward = TwistToWheels({0.33, 0.0}, kGeometry);
  EXPECT_NEAR(forward.left_radps, 10.0, 1e-12);
  EXPECT_NEAR(forward.right_radps, 10.0, 1e-12);
}

TEST(DiffDrive, SaturationKeepsCurvature) {
  const Twist2 t{0.26, 1.82};
  const WheelSpeeds raw = TwistToWheels(t, kGeometry);
  const WheelSpeeds sat = SaturateKeepingCurvature(raw, 8.0);
  EXPECT_NEAR(std::max(std::abs(sat.left_radps), std::abs(sat.right_radps)), 8.0, 1e-12);
  const Twist2 out = WheelsToTwist(sat, kGeometry);
  EXPECT_NEAR(out.angular_radps / out.linear_mps, t.angular_radps / t.linear_mps, 1e-9);
  const WheelSpeeds slow{1.0, -2.0};
  EXPECT_EQ(SaturateKeepingCurvature(slow, 8.0).left_radps, 1.0);
}

TEST(DiffDrive, AccelerationLimitMovesBothWheelsByOneFraction) {
  const WheelSpeeds next = LimitAcceleration({0, 0}, {8.0, 4.0}, 40.0, 0.02);
  EXPECT_NEAR(next.left_radps, 0.8, 1e-12);
  EXPECT_NEAR(next.right_radps, 0.4, 1e-12);
  const WheelSpeeds reached = LimitAcceleration({7.9, 3.95}, {8.0, 4.0}, 40.0, 0.02);
  EXPECT_EQ(reached.left_radps, 8.0);
}

TEST(DiffDrive, OdometryIntegratesAStraightLineAndATurn) {
  WheelOdometry odom(kGeometry);
  odom.Update(0.0, 0.0);
  odom.Update(10.0, 10.0);  // 10 rad of both wheels: 0.33 m straight
  EXPECT_NEAR(odom.pose().x_m, 0.33, 1e-12);
  EXPECT_NEAR(odom.pose().y_m, 0.0, 1e-12);
  const double turn_rad = M_PI / 2 * kGeometry.wheel_separation_m / kGeometry.wheel_radius_m;
  odom.Update(10.0 - 0.5 * turn_rad, 10.0 + 0.5 * turn_rad);  // pivot +90 degrees
  EXPECT_NEAR(odom.pose().yaw_rad, M_PI / 2, 1e-9);
  EXPECT_NEAR(odom.pose().x_m, 0.33, 1e-9);
}

}  // namespace
}  // namespace haul::agent
