// The kinematic team simulation and the pivot-then-translate executor.
#include "haul/sim/team_sim.h"

#include <gtest/gtest.h>

#include <cmath>

#include "haul/sim/metrics.h"
#include "haul/sim/mission.h"

namespace haul::sim {
namespace {

std::vector<planner::RobotSpec> Square(double half) {
  std::vector<planner::RobotSpec> team(4);
  const double xs[] = {half, -half, -half, half}, ys[] = {half, half, -half, -half};
  for (int i = 0; i < 4; ++i) team[i].offset_P = {xs[i], ys[i]};
  return team;
}

double MaxPairError(const std::vector<Pose2>& a, const std::vector<Pose2>& b) {
  double e = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = i + 1; j < a.size(); ++j) {
      e = std::max(e, std::abs(Distance(Position(a[i]), Position(a[j])) -
                               Distance(Position(b[i]), Position(b[j]))));
    }
  }
  return e;
}

TEST(TeamSim, RobotsStartOnTheFormationAroundThePayload) {
  const TeamSim sim(Square(1.0), {2.0, 3.0, kPi / 2}, {});
  EXPECT_NEAR(sim.robots_W()[0].x_m, 1.0, 1e-12);  // (1, 1) in the payload frame
  EXPECT_NEAR(sim.robots_W()[0].y_m, 4.0, 1e-12);
  EXPECT_NEAR(sim.payload_W().yaw_rad, kPi / 2, 1e-12);
}

TEST(Executor, TranslatesThePayloadByTsTimesTheVelocityAndKeepsTheFormation) {
  TeamSim sim(Square(0.3), {0.0, 0.0, 0.4}, {});
  const std::vector<Pose2> start = sim.robots_W();
  Executor executor(sim.robots());
  executor.Execute({0.03, -0.04, 0.0}, 8.0, &sim);
  EXPECT_NEAR(sim.payload_W().x_m, 0.24, 1e-9);
  EXPECT_NEAR(sim.payload_W().y_m, -0.32, 1e-9);
  EXPECT_NEAR(sim.payload_W().yaw_rad, 0.4, 1e-9);
  EXPECT_LT(MaxPairError(start, sim.robots_W()), 1e-9);
  for (const Pose2& X : sim.robots_W()) {
    EXPECT_NEAR(X.yaw_rad, std::atan2(-0.04, 0.03), 1e-6);  // every robot faces the travel
  }
}

TEST(Executor, RotatesThePayloadAboutItsCentroidWithoutMovingIt) {
  TeamSim sim(Square(1.0), {1.0, 1.0, 0.0}, {});
  const std::vector<Pose2> start = sim.robots_W();
  Executor executor(sim.robots());
  executor.Execute({0.0, 0.0, 0.05}, 8.0, &sim);
  EXPECT_NEAR(sim.payload_W().yaw_rad, 0.4, 1e-9);
  EXPECT_NEAR(sim.payload_W().x_m, 1.0, 1e-9);
  EXPECT_NEAR(sim.payload_W().y_m, 1.0, 1e-9);
  EXPECT_LT(MaxPairError(start, sim.robots_W()), 1e-9);
}

TEST(Executor, StretchesASaturatedPhaseInsteadOfExceedingWheelLimits) {
  TeamSim sim(Square(0.3), {0.0, 0.0, 0.0}, {});
  Executor executor(sim.robots());
  const double limit = 0.033 * 7.8;              // 0.2574 m/s
  executor.Execute({1.0, 0.0, 0.0}, 1.0, &sim);  // asks for 1 m/s
  EXPECT_NEAR(sim.payload_W().x_m, 1.0, 1e-9);   // the distance is still covered...
  EXPECT_GT(sim.time_s(), 1.0 / limit - 1e-6);   // ...but no faster than the wheels allow
}

TEST(TeamSim, DisturbanceShiftsPayloadAndRobotsOnceAtItsTime) {
  TeamSimOptions options;
  options.disturbance = Disturbance{1.0, {0.4, -0.1}};
  TeamSim sim(Square(0.3), {0.0, 0.0, 0.0}, options);
  const std::vector<planner::WheelSpeeds> stop(4);
  sim.Drive(stop, 0.9);
  EXPECT_FALSE(sim.disturbance_applied());
  sim.Drive(stop, 0.2);
  EXPECT_TRUE(sim.disturbance_applied());
  sim.Drive(stop, 2.0);
  EXPECT_NEAR(sim.payload_W().x_m, 0.4, 1e-12);
  EXPECT_NEAR(sim.payload_W().y_m, -0.1, 1e-12);
  EXPECT_NEAR(sim.robots_W()[0].x_m, 0.7, 1e-12);
}

TEST(TeamSim, MotorLagMakesTheTeamFallShortOfTheCommandedDistance) {
  TeamSimOptions options;
  options.motor_time_constant_s = 0.5;
  TeamSim sim(Square(0.3), {0.0, 0.0, 0.0}, options);
  const double u = 0.05 / 0.033;
  sim.Drive(std::vector<planner::WheelSpeeds>(4, {u, u}), 4.0);
  // First-order lag: x = v (T - tau (1 - exp(-T / tau))).
  EXPECT_NEAR(sim.payload_W().x_m, 0.05 * (4.0 - 0.5 * (1 - std::exp(-8.0))), 2e-3);
}

TEST(TeamSim, WheelNoiseStrainsTheFormationAndIsReproducibleFromTheSeed) {
  TeamSimOptions options;
  options.wheel_speed_noise_radps = 0.5;
  options.seed = 42;
  TeamSim a(Square(0.3), {0.0, 0.0, 0.0}, options);
  TeamSim b(Square(0.3), {0.0, 0.0, 0.0}, options);
  const std::vector<Pose2> start = a.robots_W();
  const std::vector<planner::WheelSpeeds> cmd(4, {1.0, 1.0});
  a.Drive(cmd, 5.0);
  b.Drive(cmd, 5.0);
  EXPECT_GT(MaxPairError(start, a.robots_W()), 1e-4);
  EXPECT_EQ(a.payload_W().x_m, b.payload_W().x_m);
}

TEST(FitRigid, RecoversAnyPayloadPoseFromItsRobots) {
  const std::vector<planner::RobotSpec> team = Square(0.5);
  for (const Pose2 X : {Pose2{1.0, -2.0, 0.3}, Pose2{-4.0, 0.5, -2.9}, Pose2{0.0, 0.0, 3.1}}) {
    std::vector<Pose2> robots;
    for (const auto& r : team) {
      const Vec2 p = TransformPoint(X, r.offset_P);
      robots.push_back({p.x_m, p.y_m, 0.0});
    }
    const Pose2 fit = FitRigid(team, robots, 0.0);
    EXPECT_NEAR(fit.x_m, X.x_m, 1e-12);
    EXPECT_NEAR(fit.y_m, X.y_m, 1e-12);
    EXPECT_NEAR(WrapAngle(fit.yaw_rad - X.yaw_rad), 0.0, 1e-12);
  }
}

TEST(Metrics, TimeStatsUseNearestRankP90) {
  const TimeStats t = Summarize({5, 1, 4, 2, 3, 6, 7, 8, 9, 10});
  EXPECT_EQ(t.median_ms, 5.5);
  EXPECT_EQ(t.p90_ms, 9.0);
  EXPECT_EQ(t.p99_ms, 10.0);  // rank ceil(9.9) = 10
  EXPECT_EQ(t.max_ms, 10.0);
  EXPECT_EQ(t.total_ms, 55.0);
}

TEST(Metrics, ClearanceIsCheckedBetweenSamplesToo) {
  const std::vector<Pose2> path{{-1.0, 0.2, 0.0}, {1.0, 0.2, 0.0}};
  const std::vector<planner::Obstacle> obstacles{{{0.0, 0.0}, 0.05}};
  EXPECT_NEAR(MinClearance(path, obstacles, 0.1), 0.2 - 0.05 - 0.1, 1e-12);
}

}  // namespace
}  // namespace haul::sim
