// The factor-graph planner: invariance to rigid motions of the scenario, warm starts, the
// settling step past the horizon, options validation and the method table.
#include "haul/planner/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace haul::planner {
namespace {

Task Experiment1Task() {
  Task task;
  task.start_W = {-2.0, 0.0, 0.0};
  task.goal_W = {7.0, 0.0, 0.0};
  task.steps = 20;
  for (const auto& [x, y] :
       {std::pair{1.0, 0.4}, {2.0, -0.4}, {3.0, -0.6}, {4.0, 0.7}, {5.0, 0.4}}) {
    task.obstacles.push_back({{x, y}, 0.0});
  }
  return task;
}

FactorGraphOptions PaperOptions() {
  FactorGraphOptions options;
  options.problem.noise = PresetNoise(Preset::kPaperTable);
  options.solver = PresetSolverOptions(Preset::kPaperTable);
  options.solver.function_tolerance = 1e-10;  // converge fully, so solutions can be compared
  return options;
}

Pose2 Move(const Pose2& X_AW, const Pose2& X_W) { return Compose(X_AW, X_W); }

Task MoveTask(const Task& task, const Pose2& T) {
  Task moved = task;
  moved.start_W = Move(T, task.start_W);
  moved.goal_W = Move(T, task.goal_W);
  for (Obstacle& o : moved.obstacles) o.center_W = TransformPoint(T, o.center_W);
  return moved;
}

// Runs a few receding steps, feeding each plan's second pose back as the measured pose.
std::vector<Pose2> RunSteps(const Task& task, int steps, bool reuse_problem = true) {
  FactorGraphOptions options = PaperOptions();
  options.reuse_problem = reuse_problem;
  FactorGraphPlanner planner(options);
  planner.Reset(task);
  Pose2 X = task.start_W;
  std::vector<Pose2> executed{X};
  for (int k = 0; k < steps; ++k) {
    const PlanResult plan = planner.Plan({X, k, 0.0});
    EXPECT_TRUE(plan.summary.usable) << plan.summary.termination;
    X = plan.poses_W.at(1);
    executed.push_back(X);
  }
  return executed;
}

TEST(FactorGraphPlanner, SolutionOfARotatedAndShiftedScenarioIsTheSolutionMoved) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> angle(-kPi, kPi), shift(-20.0, 20.0);
  const Task base = Experiment1Task();
  const std::vector<Pose2> reference = RunSteps(base, 12);
  for (int trial = 0; trial < 6; ++trial) {
    const Pose2 T{shift(rng), shift(rng), angle(rng)};
    const std::vector<Pose2> moved = RunSteps(MoveTask(base, T), 12);
    ASSERT_EQ(moved.size(), reference.size());
    for (size_t k = 0; k < moved.size(); ++k) {
      const Pose2 expected = Move(T, reference[k]);
      EXPECT_NEAR(moved[k].x_m, expected.x_m, 1e-5) << "trial " << trial << " step " << k;
      EXPECT_NEAR(moved[k].y_m, expected.y_m, 1e-5) << "trial " << trial << " step " << k;
      EXPECT_NEAR(WrapAngle(moved[k].yaw_rad - expected.yaw_rad), 0.0, 1e-6);
    }
  }
}

TEST(FactorGraphPlanner, UpdatingOneProblemGivesTheSameSolutionsAsRebuildingIt) {
  const std::vector<Pose2> updated = RunSteps(Experiment1Task(), 20, true);
  const std::vector<Pose2> rebuilt = RunSteps(Experiment1Task(), 20, false);
  ASSERT_EQ(updated.size(), rebuilt.size());
  for (size_t k = 0; k < updated.size(); ++k) {
    EXPECT_NEAR(updated[k].x_m, rebuilt[k].x_m, 1e-6) << k;
    EXPECT_NEAR(updated[k].y_m, rebuilt[k].y_m, 1e-6) << k;
  }
  EXPECT_NEAR(updated.back().x_m, 7.0, 1e-2);  // the horizon ran to the goal
}

TEST(FactorGraphPlanner, TurnsThePayloadTowardTheGoalHeadingAtAnyStartHeading) {
  for (double start_yaw : {-3.0, -1.2, 0.0, 2.0, 3.1}) {
    Task task;
    task.start_W = {0.0, 0.0, start_yaw};
    task.goal_W = {2.0, 1.0, WrapAngle(start_yaw + 1.0)};
    task.steps = 5;
    FactorGraphOptions options;  // reference-code sigmas: near-hard terminal prior
    options.problem.noise = PresetNoise(Preset::kReferenceCode);
    FactorGraphPlanner planner(options);
    planner.Reset(task);
    const PlanResult plan = planner.Plan({task.start_W, 0, 0.0});
    ASSERT_TRUE(plan.summary.usable);
    EXPECT_NEAR(plan.poses_W.back().x_m, 2.0, 1e-2) << start_yaw;
    EXPECT_NEAR(plan.poses_W.back().y_m, 1.0, 1e-2) << start_yaw;
    EXPECT_NEAR(WrapAngle(plan.poses_W.back().yaw_rad - task.goal_W.yaw_rad), 0.0, 2e-2);
  }
}

TEST(FactorGraphPlanner, HoldsTheMeasuredPoseConstant) {
  FactorGraphPlanner planner(PaperOptions());
  planner.Reset(Experiment1Task());
  const Pose2 measured{-1.0, 0.3, 0.2};
  const PlanResult plan = planner.Plan({measured, 2, 0.0});
  EXPECT_EQ(plan.poses_W.front().x_m, measured.x_m);
  EXPECT_EQ(plan.poses_W.front().y_m, measured.y_m);
  EXPECT_EQ(plan.poses_W.front().yaw_rad, measured.yaw_rad);
  EXPECT_EQ(plan.poses_W.size(), 20u - 2u + 1u);
  EXPECT_EQ(plan.controls_W.size(), 20u - 2u);
}

TEST(FactorGraphPlanner, SpeedFactorKeepsControlsWithinTheWheelLimit) {
  Task task;
  task.start_W = {0.0, 0.0, 0.0};
  task.goal_W = {10.0, 0.0, 0.0};  // 10 m in 2 steps of 8 s needs 0.625 m/s
  task.steps = 2;
  FactorGraphOptions options = PaperOptions();
  options.problem.max_speed_mps = 0.26;
  FactorGraphPlanner planner(options);
  planner.Reset(task);
  const PlanResult plan = planner.Plan({task.start_W, 0, 0.0});
  for (const CentroidVelocity& u : plan.controls_W) {
    EXPECT_LE(std::hypot(u.vx_mps, u.vy_mps), 0.26 + 1e-3);
  }
}

TEST(FactorGraphPlanner, PastTheHorizonPlansOneStepToTheGoal) {
  Task task = Experiment1Task();
  task.obstacles.clear();
  FactorGraphPlanner planner(PaperOptions());
  planner.Reset(task);
  const Pose2 short_of_goal{6.8, 0.1, 0.0};
  const PlanResult plan = planner.Plan({short_of_goal, 25, 0.0});
  ASSERT_EQ(plan.poses_W.size(), 2u);
  EXPECT_NEAR(plan.poses_W[1].x_m, 7.0, 1e-3);
  EXPECT_NEAR(plan.poses_W[1].y_m, 0.0, 1e-3);
}

// (0, 0) to (10, 0) in 10 steps with an obstacle 1.4 m off the line: beyond the safety radius
// plus the activation margin, so the straight reference alone would never activate it.
Task LineWithObstacleAside() {
  Task task;
  task.start_W = {0.0, 0.0, 0.0};
  task.goal_W = {10.0, 0.0, 0.0};
  task.steps = 10;
  task.obstacles = {{{4.8, 1.4}, 0.0}};
  return task;
}

// At step 4 a push has put the payload beside the obstacle.
PlanResult PlanAfterPushBesideTheObstacle(const FactorGraphOptions& options) {
  FactorGraphPlanner planner(options);
  planner.Reset(LineWithObstacleAside());
  return planner.Plan({{4.0, 2.0, 0.0}, 4, 0.0});
}

TEST(FactorGraphPlanner, SeesAnObstacleThatOnlyTheCurrentPathComesNear) {
  const Task task = LineWithObstacleAside();
  const FactorGraphOptions options = PaperOptions();
  const PlanResult plan = PlanAfterPushBesideTheObstacle(options);
  ASSERT_TRUE(plan.summary.usable);
  EXPECT_GT(plan.summary.active_obstacle_terms, 0);
  const double R = options.problem.system_radius_m + options.problem.safety_margin_m;
  for (size_t n = 0; n + 1 < plan.poses_W.size(); ++n) {
    // The way straight back to the line would pass 0.45 m from the obstacle.
    EXPECT_GT(SegmentDistance(Position(plan.poses_W[n]), Position(plan.poses_W[n + 1]),
                              task.obstacles[0].center_W),
              R - 1.1e-3)
        << "segment " << n;
  }
}

TEST(FactorGraphPlanner, SoftObstacleTermsAloneCutIntoTheSafetyRadius) {
  // The same push with the penalty rounds off: the paper's soft terms give way to the priors.
  FactorGraphOptions options = PaperOptions();
  options.problem.max_penalty_rounds = 0;
  const PlanResult plan = PlanAfterPushBesideTheObstacle(options);
  EXPECT_EQ(plan.summary.penalty_rounds, 0);
  EXPECT_LT(SegmentDistance(Position(plan.poses_W[0]), Position(plan.poses_W[1]), {4.8, 1.4}),
            0.75 - 0.02);
}

TEST(FactorGraphPlanner, FirstIntervalShrinksForTheContinuousLoop) {
  Task task = Experiment1Task();
  task.obstacles.clear();
  FactorGraphPlanner planner(PaperOptions());
  planner.Reset(task);
  const Pose2 X{-1.9, 0.0, 0.0};
  const PlanResult plan = planner.Plan({X, 0, 2.0});  // 2 s left to waypoint 1
  ASSERT_GE(plan.controls_W.size(), 1u);
  EXPECT_NEAR(plan.poses_W[1].x_m, X.x_m + 2.0 * plan.controls_W[0].vx_mps, 1e-4);
  // It heads for waypoint 1 (x = -1.55) in 2 s; the soft priors leave it a little short.
  EXPECT_GT(plan.poses_W[1].x_m, -1.65);
  EXPECT_LT(plan.poses_W[1].x_m, -1.5);
}

TEST(FactorGraphPlanner, RejectsInvalidOptionsNamingTheField) {
  FactorGraphOptions options;
  options.problem.time_step_s = -1.0;
  try {
    FactorGraphPlanner planner(options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "FactorGraphPlanner: time_step_s must be a finite number > 0, got -1");
  }
  options = FactorGraphOptions{};
  options.problem.noise.motion[2] = 0.0;
  EXPECT_THROW(FactorGraphPlanner{options}, std::invalid_argument);
  options = FactorGraphOptions{};
  options.solver.max_iterations = 0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "solver.max_iterations must be >= 1, got 0");
}

TEST(Presets, NamesRoundTrip) {
  for (Preset p : {Preset::kPaperTable, Preset::kReferenceCode}) {
    EXPECT_EQ(PresetFromName(PresetName(p)), p);
  }
  for (LinearSolver s :
       {LinearSolver::kSparseNormalCholeskySuiteSparse, LinearSolver::kSparseNormalCholeskyEigen,
        LinearSolver::kDenseNormalCholesky, LinearSolver::kDenseQr}) {
    EXPECT_EQ(LinearSolverFromName(LinearSolverName(s)), s);
  }
  try {
    PresetFromName("paper");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown preset 'paper' (known: paper-table, reference-code)");
  }
}

TEST(Presets, PaperTableUsesTheTableVariances) {
  const NoiseSigmas n = PresetNoise(Preset::kPaperTable);
  EXPECT_NEAR(n.state[0] * n.state[0], 0.1, 1e-12);
  EXPECT_NEAR(n.state[2] * n.state[2], 0.02, 1e-12);
  EXPECT_NEAR(n.terminal[0] * n.terminal[0], 0.1, 1e-12);
  EXPECT_NEAR(n.motion[0] * n.motion[0], 1e-4, 1e-15);
  EXPECT_NEAR(n.motion[2] * n.motion[2], 2e-5, 1e-15);
  EXPECT_NEAR(n.obstacle * n.obstacle, 0.01, 1e-12);
  EXPECT_EQ(PresetSolverOptions(Preset::kPaperTable).function_tolerance, 1e-2);
  EXPECT_EQ(PresetSolverOptions(Preset::kReferenceCode).function_tolerance, 0.1);
  EXPECT_EQ(PresetNoise(Preset::kReferenceCode).terminal[0], 1e-3);
}

TEST(PlanningReference, GoesAroundBlockingObstaclesAndKeepsTheStraightLineOtherwise) {
  ProblemOptions options;
  Task task = Experiment1Task();
  const std::vector<Pose2> detour = PlanningReference(task, options);
  const double R = options.system_radius_m + options.safety_margin_m;
  for (size_t n = 0; n + 1 < detour.size(); ++n) {
    for (const Obstacle& o : task.obstacles) {
      EXPECT_GE(SegmentDistance(Position(detour[n]), Position(detour[n + 1]), o.center_W), R)
          << "segment " << n;
    }
  }
  task.obstacles = {{{1.0, 3.0}, 0.2}};  // far off the line
  const std::vector<Pose2> straight = PlanningReference(task, options);
  const std::vector<Pose2> line = ReferencePath(task);
  for (size_t n = 0; n < line.size(); ++n) EXPECT_NEAR(straight[n].y_m, line[n].y_m, 1e-12);
}

}  // namespace
}  // namespace haul::planner

namespace haul::planner {
namespace {

// A line of four robots across the way (1.5 m wide), walls of discs along y = +-0.77 from
// x = 2 to 4: the corridor's 1.14 m between the discs' edges fits the line turned, not across.
struct Corridor {
  Task task;
  FactorGraphOptions options;
};

Corridor CorridorTask() {
  Corridor c;
  c.task.start_W = {0.0, 0.0, 0.0};
  c.task.goal_W = {6.0, 0.0, 0.0};
  c.task.steps = 20;
  for (double x = 2.0; x <= 4.0 + 1e-9; x += 0.25) {
    c.task.obstacles.push_back({{x, 0.77}, 0.2});
    c.task.obstacles.push_back({{x, -0.77}, 0.2});
  }
  c.options = PaperOptions();
  c.options.problem.system_radius_m = 0.3;
  c.options.problem.robot_radius_m = 0.12;
  c.options.problem.robot_offsets_P = {{0.15, 0.75}, {0.15, -0.75}, {-0.15, 0.75}, {-0.15, -0.75}};
  c.options.problem.max_speed_mps = 0.26;
  c.options.problem.max_yaw_rate_radps = 0.3;
  return c;
}

TEST(PlanningReference, WithFootprintsTurnsThePosesWhoseRobotsWouldTouchAnObstacle) {
  const Corridor c = CorridorTask();
  const std::vector<Pose2> turned = PlanningReference(c.task, c.options.problem);
  ProblemOptions bubble = c.options.problem;
  bubble.robot_offsets_P.clear();
  const std::vector<Pose2> straight = PlanningReference(c.task, bubble);
  int inside = 0;
  for (size_t n = 0; n < turned.size(); ++n) {
    EXPECT_DOUBLE_EQ(straight[n].yaw_rad, 0.0);
    if (turned[n].x_m > 2.2 && turned[n].x_m < 3.8) {
      ++inside;
      EXPECT_GT(std::abs(turned[n].yaw_rad), 1.2) << "pose " << n;
    } else if (turned[n].x_m < 1.0 || turned[n].x_m > 5.0) {
      EXPECT_DOUBLE_EQ(turned[n].yaw_rad, 0.0) << "pose " << n;  // clear: left alone
    }
  }
  EXPECT_GE(inside, 4);
  // One way round all through the corridor: no swap of +90 for -90 halfway.
  for (size_t n = 1; n < turned.size(); ++n) {
    EXPECT_LT(std::abs(WrapAngle(turned[n].yaw_rad - turned[n - 1].yaw_rad)), 1.6) << n;
  }
}

// The receding loop of the planner alone, executing each plan's first step exactly.
std::vector<Pose2> Drive(const Corridor& c) {
  FactorGraphPlanner planner(c.options);
  planner.Reset(c.task);
  std::vector<Pose2> executed = {c.task.start_W};
  for (int step = 0; step < c.task.steps; ++step) {
    const PlanResult plan = planner.Plan({executed.back(), step, 0.0});
    if (plan.poses_W.size() < 2) break;
    executed.push_back(plan.poses_W[1]);
  }
  return executed;
}

// The smallest distance of any robot's centre to any obstacle's edge along the executed poses.
double RobotClearance(const Corridor& c, const std::vector<Pose2>& path) {
  double clearance = 1e9;
  for (const Pose2& X : path) {
    for (const Vec2& offset : c.options.problem.robot_offsets_P) {
      for (const Obstacle& o : c.task.obstacles) {
        clearance = std::min(clearance,
                             Distance(TransformPoint(X, offset), o.center_W) - o.radius_m);
      }
    }
  }
  return clearance;
}

TEST(FactorGraphPlanner, WithoutFootprintsThePayloadsDiscAloneDrivesTheRobotsIntoTheWalls) {
  Corridor c = CorridorTask();
  c.options.problem.robot_offsets_P.clear();  // the 0.3 m payload disc fits; the robots do not
  const std::vector<Pose2> path = Drive(c);
  c = CorridorTask();
  EXPECT_LT(RobotClearance(c, path), 0.12);  // some robot's disc (0.12 m) on a wall disc
}

TEST(FactorGraphPlanner, WithFootprintsTurnsTheTeamThroughAGapItsBubbleCannotPass) {
  const Corridor c = CorridorTask();
  const std::vector<Pose2> path = Drive(c);
  EXPECT_GT(RobotClearance(c, path), 0.12 + 0.2);  // and most of the 0.25 m margin kept
  ASSERT_EQ(path.size(), 21u);
  EXPECT_LT(Distance(Position(path.back()), Position(c.task.goal_W)), 0.05);
  for (const Pose2& X : path) {
    for (const Vec2& offset : c.options.problem.robot_offsets_P) {
      const Vec2 robot = TransformPoint(X, offset);
      for (const Obstacle& o : c.task.obstacles) {
        EXPECT_GT(Distance(robot, o.center_W), o.radius_m + 0.12) << "at x " << X.x_m;
      }
    }
    if (X.x_m > 2.3 && X.x_m < 3.7) {
      EXPECT_GT(std::abs(X.yaw_rad), 1.2) << "at x " << X.x_m;
    }
  }
}

}  // namespace
}  // namespace haul::planner
