#include "haul/common/se2.h"

#include <gtest/gtest.h>

#include <random>

namespace haul {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenRangeMinusPiToPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), -kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), -kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(WrapAngle(-3.0 * kPi / 2.0), kPi / 2.0, 1e-12);
  EXPECT_NEAR(WrapAngle(20.0 * kPi + 0.1), 0.1, 1e-9);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-100.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = any(rng);
    const double w = WrapAngle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
  }
}

TEST(Compose, TranslatesInTheParentFrame) {
  const Pose2 X_AB{1.0, 2.0, kPi / 2.0};
  const Pose2 X_BC{1.0, 0.0, kPi / 2.0};
  const Pose2 X_AC = Compose(X_AB, X_BC);
  EXPECT_NEAR(X_AC.x_m, 1.0, 1e-12);
  EXPECT_NEAR(X_AC.y_m, 3.0, 1e-12);
  EXPECT_NEAR(X_AC.yaw_rad, -kPi, 1e-12);  // pi wraps to -pi
}

TEST(Between, IsTheInverseOfCompose) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-10.0, 10.0), ang(-4.0, 4.0);
  for (int i = 0; i < 500; ++i) {
    const Pose2 X_AB{pos(rng), pos(rng), ang(rng)};
    const Pose2 X_BC{pos(rng), pos(rng), ang(rng)};
    const Pose2 X_AC = Compose(X_AB, X_BC);
    const Pose2 back = Between(X_AB, X_AC);
    EXPECT_NEAR(back.x_m, X_BC.x_m, 1e-9);
    EXPECT_NEAR(back.y_m, X_BC.y_m, 1e-9);
    EXPECT_NEAR(WrapAngle(back.yaw_rad - X_BC.yaw_rad), 0.0, 1e-9);
    const Pose2 identity = Compose(X_AB, Inverse(X_AB));
    EXPECT_NEAR(identity.x_m, 0.0, 1e-9);
    EXPECT_NEAR(identity.y_m, 0.0, 1e-9);
    EXPECT_NEAR(identity.yaw_rad, 0.0, 1e-9);
  }
}

TEST(TransformPoint, RotatesThenTranslates) {
  const Vec2 p = TransformPoint({1.0, 1.0, kPi / 2.0}, {2.0, 0.0});
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  EXPECT_NEAR(p.y_m, 3.0, 1e-12);
  EXPECT_NEAR(Distance({0, 0}, {3, 4}), 5.0, 1e-12);
}

TEST(IsFinite, RejectsNaNAndInfinityInAnyComponent) {
  EXPECT_TRUE(IsFinite(Pose2{1, 2, 3}));
  EXPECT_FALSE(IsFinite(Pose2{1, std::nan(""), 3}));
  EXPECT_FALSE(IsFinite(Twist2{0.0, HUGE_VAL}));
}

}  // namespace
}  // namespace haul
