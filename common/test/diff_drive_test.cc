#include "haul/common/diff_drive.h"

#include <gtest/gtest.h>

#include <random>

namespace haul {
namespace {

TEST(DiffDrive, PureRotationTurnsTheWheelsOppositeWays) {
  const WheelSpeeds w = TwistToWheels({0.0, 1.0}, {0.05, 0.3});
  EXPECT_DOUBLE_EQ(w.left_radps, -3.0);
  EXPECT_DOUBLE_EQ(w.right_radps, 3.0);
  const WheelSpeeds s = TwistToWheels({0.1, 0.0}, {0.05, 0.3});
  EXPECT_DOUBLE_EQ(s.left_radps, 2.0);
  EXPECT_DOUBLE_EQ(s.right_radps, 2.0);
}

TEST(DiffDrive, ForwardKinematicsInvertsInverseKinematics) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> v(-1.0, 1.0), r(0.01, 0.2), l(0.1, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const DiffDriveGeometry g{r(rng), l(rng)};
    const Twist2 t{v(rng), 3.0 * v(rng)};
    const Twist2 back = WheelsToTwist(TwistToWheels(t, g), g);
    EXPECT_NEAR(back.linear_mps, t.linear_mps, 1e-12);
    EXPECT_NEAR(back.angular_radps, t.angular_radps, 1e-12);
  }
}

}  // namespace
}  // namespace haul
