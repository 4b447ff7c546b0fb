#include "haul/planner/mpc.h"

#include "haul/planner/methods.h"

#include <gtest/gtest.h>

#include <random>

#include "mpc_problem.h"

namespace haul::planner {
namespace {

using internal::MpcStage;

MpcStage RandomStage(std::mt19937& rng, int h, bool penalty) {
  std::uniform_real_distribution<double> pos(-3.0, 3.0), vel(-0.1, 0.1), dt(0.5, 8.0);
  MpcStage s;
  s.x0 = {pos(rng), pos(rng)};
  for (int i = 0; i < h; ++i) {
    s.x_ref.push_back({pos(rng), pos(rng)});
    s.v_ref.push_back({vel(rng), vel(rng)});
    s.dt_s.push_back(dt(rng));
  }
  s.terminal_ref = {pos(rng), pos(rng)};
  for (int j = 0; j < 3; ++j) s.obstacles.push_back({{pos(rng), pos(rng)}, 2.5});
  s.w_state = 1.3;
  s.w_terminal = 7.0;
  s.w_control = 0.4;
  if (penalty) {
    s.w_motion = 0.1;
    s.w_obstacle = 2.0;
  }
  return s;
}

std::vector<double> RandomPoint(std::mt19937& rng, const MpcStage& s) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<double> z(s.dimension());
  for (double& v : z) v = u(rng);
  return z;
}

// Central differences of a vector function f: R^n -> R^m, row-major m x n.
template <class F>
std::vector<double> NumericJacobian(F f, std::vector<double> z, int m) {
  const int n = static_cast<int>(z.size());
  std::vector<double> jac(m * n), plus(m), minus(m);
  const double h = 1e-6;
  for (int c = 0; c < n; ++c) {
    const double keep = z[c];
    z[c] = keep + h;
    f(z.data(), plus.data());
    z[c] = keep - h;
    f(z.data(), minus.data());
    z[c] = keep;
    for (int r = 0; r < m; ++r) jac[r * n + c] = (plus[r] - minus[r]) / (2 * h);
  }
  return jac;
}

TEST(MpcStage, CostGradientMatchesNumericForBothFormulations) {
  std::mt19937 rng(42);
  for (bool penalty : {false, true}) {
    for (int trial = 0; trial < 200; ++trial) {
      const MpcStage s = RandomStage(rng, 1 + trial % 4, penalty);
      const std::vector<double> z = RandomPoint(rng, s);
      std::vector<double> g(s.dimension());
      s.Cost(z.data(), g.data());
      const auto num =
          NumericJacobian([&](const double* x, double* out) { out[0] = s.Cost(x, nullptr); }, z, 1);
      for (int i = 0; i < s.dimension(); ++i) {
        ASSERT_NEAR(g[i], num[i], 1e-5 * (1.0 + std::abs(num[i])))
            << "penalty " << penalty << " trial " << trial << " component " << i;
      }
    }
  }
}

TEST(MpcStage, MotionAndClearanceJacobiansMatchNumeric) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const MpcStage s = RandomStage(rng, 1 + trial % 4, false);
    const std::vector<double> z = RandomPoint(rng, s);
    const int n = s.dimension();
    std::vector<double> r(s.num_equalities()), jac(s.num_equalities() * n);
    s.MotionResiduals(z.data(), r.data(), jac.data());
    auto num =
        NumericJacobian([&](const double* x, double* out) { s.MotionResiduals(x, out, nullptr); },
                        z, s.num_equalities());
    for (size_t i = 0; i < jac.size(); ++i) ASSERT_NEAR(jac[i], num[i], 1e-6) << trial;

    std::vector<double> c(s.num_inequalities()), cjac(s.num_inequalities() * n);
    s.ClearanceConstraints(z.data(), c.data(), cjac.data());
    num = NumericJacobian(
        [&](const double* x, double* out) { s.ClearanceConstraints(x, out, nullptr); }, z,
        s.num_inequalities());
    for (size_t i = 0; i < cjac.size(); ++i) ASSERT_NEAR(cjac[i], num[i], 1e-5) << trial;
  }
}

TEST(MpcStage, ClearanceIsSafeAtZeroDistance) {
  MpcStage s;
  s.x0 = {0.0, 0.0};
  s.x_ref = {{1.0, 0.0}};
  s.v_ref = {{0.0, 0.0}};
  s.dt_s = {1.0};
  s.terminal_ref = {1.0, 0.0};
  s.obstacles = {{{1.0, 0.0}, 0.75}};
  s.w_obstacle = 1.0;
  std::vector<double> z = {1.0, 0.0, 1.0, 0.0};  // x_1 exactly on the obstacle
  std::vector<double> g(4), c(1), jac(4);
  const double cost = s.Cost(z.data(), g.data());
  s.ClearanceConstraints(z.data(), c.data(), jac.data());
  EXPECT_TRUE(std::isfinite(cost));
  for (double v : g) EXPECT_TRUE(std::isfinite(v));
  EXPECT_DOUBLE_EQ(c[0], 0.75);
  for (double v : jac) EXPECT_TRUE(std::isfinite(v));
}

TEST(MpcPresetOptions, UsesTableTwoAndRejectsUnknownNames) {
  const MpcOptions c = MpcPresetOptions("mpc-c-g", ProblemOptions{});
  EXPECT_EQ(c.formulation, MpcFormulation::kConstrained);
  EXPECT_EQ(c.algorithm, MpcAlgorithm::kGradient);
  EXPECT_DOUBLE_EQ(c.weights.terminal, 1e3);
  EXPECT_DOUBLE_EQ(c.weights.control, 1e-3);
  EXPECT_DOUBLE_EQ(c.relative_tolerance, 1e-4);
  const MpcOptions p = MpcPresetOptions("mpc-p-gf", ProblemOptions{});
  EXPECT_EQ(p.formulation, MpcFormulation::kPenalty);
  EXPECT_EQ(p.algorithm, MpcAlgorithm::kGradientFree);
  EXPECT_DOUBLE_EQ(p.weights.motion, 0.1);
  EXPECT_DOUBLE_EQ(p.relative_tolerance, 1e-2);
  try {
    MpcPresetOptions("mpc-x", ProblemOptions{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown MPC method 'mpc-x' (known: mpc-c-g, mpc-c-gf, mpc-p-g, mpc-p-gf)");
  }
}

TEST(MpcPlanner, ConstrainedGradientStepKeepsClearanceAndFollowsTheModel) {
  ProblemOptions problem;
  problem.route_around_obstacles = false;
  MpcPlanner planner("mpc-c-g", MpcPresetOptions("mpc-c-g", problem));
  Task task;
  task.start_W = {-2.0, 0.0, 0.0};
  task.goal_W = {7.0, 0.0, 0.0};
  task.steps = 20;
  task.obstacles = {{{-1.0, 0.3}, 0.0}};  // 0.3 m off the line, right ahead
  planner.Reset(task);
  const PlanResult r = planner.Plan({task.start_W, 0, 0.0});
  ASSERT_TRUE(r.summary.usable) << r.summary.termination;
  ASSERT_EQ(r.poses_W.size(), 3u);
  for (size_t i = 1; i < r.poses_W.size(); ++i) {
    const double d = SegmentDistance(Position(r.poses_W[i - 1]), Position(r.poses_W[i]),
                                     task.obstacles[0].center_W);
    EXPECT_GE(d, 0.75 - 1e-3) << "segment " << i;
  }
  // Motion model holds for the executed control.
  EXPECT_NEAR(r.poses_W[1].x_m, -2.0 + 8.0 * r.controls_W[0].vx_mps, 1e-3);
  EXPECT_NEAR(r.poses_W[1].y_m, 8.0 * r.controls_W[0].vy_mps, 1e-3);
  EXPECT_GT(r.summary.iterations, 0);
  EXPECT_GT(r.summary.solve_time_s, 0.0);
}

TEST(MakePlanner, BuildsEveryMethodByNameAndRejectsUnknownOnes) {
  for (const std::string& method : PlannerMethods()) {
    EXPECT_EQ(MakePlanner(method, FactorGraphOptions{})->name(), method);
  }
  try {
    MakePlanner("mpc-c", FactorGraphOptions{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown method 'mpc-c' (known: fg, mpc-c-g, mpc-c-gf, mpc-p-g, mpc-p-gf)");
  }
}

}  // namespace
}  // namespace haul::planner
