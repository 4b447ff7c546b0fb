// Property tests: every analytic Jacobian against central differences at many seeded random
// points and headings, plus the residuals' defining values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "factors.h"

namespace haul::planner::internal {
namespace {

constexpr int kTrials = 500;

// Compares analytic and central-difference Jacobians of `cost` at `blocks`.
void ExpectJacobiansMatch(const ceres::CostFunction& cost, std::vector<std::vector<double>> blocks,
                          const char* what, int trial) {
  const int m = cost.num_residuals();
  std::vector<const double*> params;
  for (auto& b : blocks) params.push_back(b.data());
  std::vector<std::vector<double>> J(blocks.size());
  std::vector<double*> J_ptr;
  for (size_t i = 0; i < blocks.size(); ++i) {
    J[i].assign(m * blocks[i].size(), 0.0);
    J_ptr.push_back(J[i].data());
  }
  std::vector<double> r(m), r_plus(m), r_minus(m);
  ASSERT_TRUE(cost.Evaluate(params.data(), r.data(), J_ptr.data()));
  const double h = 1e-6;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const size_t n = blocks[i].size();
    for (size_t k = 0; k < n; ++k) {
      const double saved = blocks[i][k];
      blocks[i][k] = saved + h;
      ASSERT_TRUE(cost.Evaluate(params.data(), r_plus.data(), nullptr));
      blocks[i][k] = saved - h;
      ASSERT_TRUE(cost.Evaluate(params.data(), r_minus.data(), nullptr));
      blocks[i][k] = saved;
      for (int row = 0; row < m; ++row) {
        const double numeric = (r_plus[row] - r_minus[row]) / (2 * h);
        const double analytic = J[i][row * n + k];
        EXPECT_NEAR(analytic, numeric, 1e-5 * (1.0 + std::abs(numeric)))
            << what << " trial " << trial << " block " << i << " row " << row << " col " << k;
      }
    }
  }
}

class Random {
 public:
  explicit Random(uint64_t seed) : rng_(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  std::array<double, 3> Sigmas() {
    return {Uniform(0.01, 2.0), Uniform(0.01, 2.0), Uniform(0.01, 2.0)};
  }

 private:
  std::mt19937_64 rng_;
};

TEST(PosePriorCost, AnalyticJacobianMatchesNumericAtAnyHeading) {
  Random rnd(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 target{rnd.Uniform(-10, 10), rnd.Uniform(-10, 10), rnd.Uniform(-kPi, kPi)};
    PosePriorCost cost;
    cost.Set(target, rnd.Sigmas());
    // Stay away from the +-pi wrap of the yaw residual, where it jumps by design.
    const double yaw = target.yaw_rad + rnd.Uniform(-3.0, 3.0);
    ExpectJacobiansMatch(cost, {{rnd.Uniform(-10, 10), rnd.Uniform(-10, 10), yaw}}, "prior", trial);
  }
}

TEST(PosePriorCost, ResidualIsTheErrorInTheTargetFrame) {
  PosePriorCost cost;
  cost.Set({1.0, 2.0, kPi / 2}, {0.5, 0.25, 0.1});
  const double C[3] = {1.0, 3.0, kPi / 2 + 0.05};  // 1 m ahead along the target's heading
  const double* params[] = {C};
  double r[3];
  ASSERT_TRUE(cost.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 1.0 / 0.5, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], 0.05 / 0.1, 1e-12);
}

TEST(SpeedCost, AnalyticJacobianMatchesNumericInsideAndOutsideTheHinge) {
  Random rnd(12);
  int hinge_active = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    SpeedCost cost;
    const SpeedCost::Limits limits{rnd.Uniform(0.05, 0.5), rnd.Uniform(0.05, 0.5), 1e-2};
    cost.Set({rnd.Uniform(-0.3, 0.3), rnd.Uniform(-0.3, 0.3), rnd.Uniform(-0.3, 0.3)},
             rnd.Uniform(-kPi, kPi), rnd.Sigmas(), limits);
    const std::vector<double> u{rnd.Uniform(-0.6, 0.6), rnd.Uniform(-0.6, 0.6),
                                rnd.Uniform(-0.6, 0.6)};
    // Skip points at the hinges' kinks, where the derivative is one-sided.
    if (std::abs(std::hypot(u[0], u[1]) - limits.max_speed_mps) < 1e-4) continue;
    if (std::abs(std::abs(u[2]) - limits.max_yaw_rate_radps) < 1e-4) continue;
    if (std::hypot(u[0], u[1]) > limits.max_speed_mps) ++hinge_active;
    ExpectJacobiansMatch(cost, {u}, "speed", trial);
  }
  EXPECT_GT(hinge_active, kTrials / 10);  // the hinge branch was exercised
}

TEST(SpeedCost, HingeIsZeroWithinTheLimitAndGrowsBeyondIt) {
  SpeedCost cost;
  cost.Set({0.0, 0.0, 0.0}, 0.3, {1.0, 1.0, 1.0}, {0.2, 0.4, 1e-3});
  const double inside[3] = {0.1, 0.1, 0.3};
  const double outside[3] = {0.3, 0.4, -0.5};
  double r[5];
  const double* p_in[] = {inside};
  ASSERT_TRUE(cost.Evaluate(p_in, r, nullptr));
  EXPECT_EQ(r[3], 0.0);
  EXPECT_EQ(r[4], 0.0);
  const double* p_out[] = {outside};
  ASSERT_TRUE(cost.Evaluate(p_out, r, nullptr));
  EXPECT_NEAR(r[3], (0.5 - 0.2) / 1e-3, 1e-9);
  EXPECT_NEAR(r[4], (0.5 - 0.4) / 1e-3, 1e-9);
}

TEST(MotionCost, AnalyticJacobianMatchesNumericAtAnyHeading) {
  Random rnd(13);
  for (int trial = 0; trial < kTrials; ++trial) {
    MotionCost cost;
    const double dt = rnd.Uniform(0.1, 10.0);
    cost.Set(dt, rnd.Uniform(-kPi, kPi), rnd.Sigmas());
    const double yaw0 = rnd.Uniform(-kPi, kPi);
    const double w = rnd.Uniform(-0.1, 0.1);
    const double yaw1 = yaw0 + dt * w + rnd.Uniform(-2.5, 2.5);
    ExpectJacobiansMatch(cost,
                         {{rnd.Uniform(-10, 10), rnd.Uniform(-10, 10), yaw0},
                          {rnd.Uniform(-1, 1), rnd.Uniform(-1, 1), w},
                          {rnd.Uniform(-10, 10), rnd.Uniform(-10, 10), yaw1}},
                         "motion", trial);
  }
}

TEST(MotionCost, ResidualVanishesOnTheModel) {
  MotionCost cost;
  cost.Set(8.0, 1.2, {1e-3, 1e-3, 1e-3});
  const double C0[3] = {1.0, -2.0, 3.0};
  const double U[3] = {0.05, -0.02, 0.01};
  const double C1[3] = {1.0 + 8 * 0.05, -2.0 - 8 * 0.02, WrapAngle(3.0 + 8 * 0.01)};
  const double* params[] = {C0, U, C1};
  double r[3];
  ASSERT_TRUE(cost.Evaluate(params, r, nullptr));
  for (double v : r) EXPECT_NEAR(v, 0.0, 1e-9);
}

TEST(ObstacleSegmentCost, AnalyticJacobianMatchesNumericOnSegments) {
  Random rnd(14);
  int inside = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    ObstacleSegmentCost cost;
    const Vec2 o{rnd.Uniform(-1, 1), rnd.Uniform(-1, 1)};
    const double R = rnd.Uniform(0.3, 1.5);
    cost.Set(o, R, rnd.Uniform(0.05, 1.0));
    const std::vector<double> a{rnd.Uniform(-2, 2), rnd.Uniform(-2, 2), rnd.Uniform(-kPi, kPi)};
    const std::vector<double> b{rnd.Uniform(-2, 2), rnd.Uniform(-2, 2), rnd.Uniform(-kPi, kPi)};
    double t = 0.0;
    const double d = SegmentDistance({a[0], a[1]}, {b[0], b[1]}, o, &t);
    // Skip the kinks: the bubble's edge and the segment's end points.
    if (std::abs(d - R) < 1e-4 || d < 1e-4) continue;
    if (d < R) ++inside;
    ExpectJacobiansMatch(cost, {a, b}, "obstacle", trial);
  }
  EXPECT_GT(inside, kTrials / 10);
}

TEST(ObstacleSegmentCost, SeesAnObstacleBetweenWaypoints) {
  ObstacleSegmentCost cost;
  cost.Set({0.0, 0.0}, 0.75, 1.0);
  const double a[3] = {-1.0, 0.1, 0.0};  // both ends are 1 m away, the middle only 0.1 m
  const double b[3] = {1.0, 0.1, 0.0};
  const double* params[] = {a, b};
  double r = 0.0;
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_NEAR(r, 1.0 - 0.1 / 0.75, 1e-12);
}

TEST(ObstacleSegmentCost, FiniteJacobianWhenThePathCrossesTheCentre) {
  ObstacleSegmentCost cost;
  cost.Set({0.0, 0.0}, 0.75, 0.1);
  const double a[3] = {-1.0, 0.0, 0.0};
  const double b[3] = {1.0, 0.0, 0.0};
  const double* params[] = {a, b};
  double r = 0.0;
  double Ja[3], Jb[3];
  double* J[] = {Ja, Jb};
  ASSERT_TRUE(cost.Evaluate(params, &r, J));
  EXPECT_NEAR(r, 10.0, 1e-12);
  for (double v : Ja) EXPECT_TRUE(std::isfinite(v));
  for (double v : Jb) EXPECT_TRUE(std::isfinite(v));
  EXPECT_GT(std::abs(Ja[1]) + std::abs(Jb[1]), 0.0);  // it still pushes the path sideways
}

TEST(RobotObstacleCost, AnalyticJacobianMatchesNumericAtAnySampleOfTheStep) {
  Random rnd(21);
  int inside = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    RobotObstacleCost cost;
    const Vec2 o{rnd.Uniform(-1, 1), rnd.Uniform(-1, 1)};
    const double R = rnd.Uniform(0.3, 1.5);
    const Vec2 offset{rnd.Uniform(-1, 1), rnd.Uniform(-1, 1)};
    cost.Set(o, R, rnd.Uniform(0.05, 1.0), offset, {rnd.Uniform(0, 1), trial % 2 == 0});
    const std::vector<double> a{rnd.Uniform(-2, 2), rnd.Uniform(-2, 2), rnd.Uniform(-kPi, kPi)};
    // The turn within a step stays short of a half turn (the wrap's jump is not a step's).
    const std::vector<double> b{rnd.Uniform(-2, 2), rnd.Uniform(-2, 2), a[2] + rnd.Uniform(-2, 2)};
    const double intrusion = cost.Intrusion(a.data(), b.data());
    if (std::abs(intrusion) < 1e-4 || intrusion > R - 1e-4) continue;  // the kinks
    if (intrusion > 0) ++inside;
    ExpectJacobiansMatch(cost, {a, b}, "robot obstacle", trial);
  }
  EXPECT_GT(inside, kTrials / 10);
}

TEST(RobotObstacleCost, TurningTheTeamMovesTheRobotOffTheObstacle) {
  // A robot 1 m to the payload's left; an obstacle 1 m left of the centroid, radius 0.5.
  RobotObstacleCost cost;
  cost.Set({0.0, 1.0}, 0.5, 1.0, {0.0, 1.0}, {1.0, false});
  const double a[3] = {0.0, 0.0, 0.0};
  double b[3] = {0.0, 0.0, 0.0};
  const double* params[] = {a, b};
  double r = 0.0;
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_NEAR(r, 1.0, 1e-12);  // right on the obstacle's centre
  b[2] = kPi / 2;              // turned a quarter: the robot is at (-1, 0), 1.41 m away
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_EQ(r, 0.0);
  // Halfway through the turn (beta 0.5) the robot is at 45 degrees, 0.77 m away: inside 0.8.
  cost.Set({0.0, 1.0}, 0.8, 1.0, {0.0, 1.0}, {0.5, false});
  ASSERT_TRUE(cost.Evaluate(params, &r, nullptr));
  EXPECT_NEAR(r, 1.0 - std::hypot(std::sin(kPi / 4), 1.0 - std::cos(kPi / 4)) / 0.8, 1e-9);
}

TEST(RobotObstacleCost, TheDriveSampleSeesAnObstacleBetweenTheWaypoints) {
  // The robot 0.5 m to the payload's left; the payload drives from (-2, 0) to (2, 0) at yaw 0,
  // so the robot passes (0, 0.5): right over an obstacle there, which neither end comes near.
  RobotObstacleCost drive, end;
  drive.Set({0.0, 0.5}, 0.3, 1.0, {0.0, 0.5}, {1.0, true});
  end.Set({0.0, 0.5}, 0.3, 1.0, {0.0, 0.5}, {1.0, false});
  const double a[3] = {-2.0, 0.0, 0.0};
  const double b[3] = {2.0, 0.0, 0.0};
  const double* params[] = {a, b};
  double r = 0.0;
  ASSERT_TRUE(end.Evaluate(params, &r, nullptr));
  EXPECT_EQ(r, 0.0);
  ASSERT_TRUE(drive.Evaluate(params, &r, nullptr));
  EXPECT_NEAR(r, 1.0, 1e-12);
  EXPECT_NEAR(drive.Intrusion(a, b), 0.3, 1e-12);
}

TEST(SegmentDistance, ClampsToTheEndPoints) {
  double t = -1.0;
  EXPECT_NEAR(SegmentDistance({0, 0}, {1, 0}, {2, 1}, &t), std::hypot(1.0, 1.0), 1e-12);
  EXPECT_EQ(t, 1.0);
  EXPECT_NEAR(SegmentDistance({0, 0}, {1, 0}, {0.25, -2}, &t), 2.0, 1e-12);
  EXPECT_NEAR(t, 0.25, 1e-12);
  EXPECT_NEAR(SegmentDistance({1, 1}, {1, 1}, {1, 3}, &t), 2.0, 1e-12);
}

}  // namespace
}  // namespace haul::planner::internal
