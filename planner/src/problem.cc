#include "haul/planner/problem.h"

#include "detour.h"
#include "haul/common/checks.h"
#include "haul/common/names.h"
#include "haul/common/team_config.h"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <stdexcept>

namespace haul::planner {
namespace {

bool CheckSigmas(const std::array<double, 3>& sigmas, const char* name, std::string* error) {
  for (size_t i = 0; i < sigmas.size(); ++i) {
    const std::string field = std::string("noise.") + name + "[" + std::to_string(i) + "]";
    if (!CheckPositive(field, sigmas[i], error)) return false;
  }
  return true;
}

// The team file's spellings (haul/common/team_config.h), so that its loader checks the same names.
constexpr NamedValue<Preset> kPresets[] = {{Preset::kPaperTable, kPlannerPresetNames[0]},
                                           {Preset::kReferenceCode, kPlannerPresetNames[1]}};

constexpr NamedValue<LinearSolver> kSolvers[] = {
    {LinearSolver::kSparseNormalCholeskySuiteSparse, "sparse_normal_cholesky"},
    {LinearSolver::kSparseNormalCholeskyEigen, "sparse_normal_cholesky_eigen"},
    {LinearSolver::kDenseNormalCholesky, "dense_normal_cholesky"},
    {LinearSolver::kDenseQr, "dense_qr"}};

}  // namespace

std::string_view PresetName(Preset preset) { return NameOf(kPresets, preset); }

Preset PresetFromName(std::string_view name) { return ValueOf(kPresets, name, "preset"); }

std::string_view LinearSolverName(LinearSolver solver) { return NameOf(kSolvers, solver); }

LinearSolver LinearSolverFromName(std::string_view name) {
  return ValueOf(kSolvers, name, "linear solver");
}

NoiseSigmas PresetNoise(Preset preset) {
  NoiseSigmas noise;
  if (preset == Preset::kPaperTable) {
    // Table II lists variances; sigma = sqrt(variance). The table gives no yaw-rate entry for
    // the control prior, so it reuses the translational one.
    const double s_state = std::sqrt(0.1);
    noise.state = {s_state, s_state, std::sqrt(0.02)};
    noise.terminal = noise.state;
    noise.control = {std::sqrt(0.1), std::sqrt(0.1), std::sqrt(0.1)};
    noise.motion = {std::sqrt(1e-4), std::sqrt(1e-4), std::sqrt(2e-5)};
    noise.obstacle = std::sqrt(0.01);
  } else {
    // The code's GTSAM sigmas. Its motion factor had no yaw row; 1e-3 rad is our choice.
    noise.state = {1.0, 1.0, 0.2};
    noise.terminal = {1e-3, 1e-3, 1e-2};
    noise.control = {1.0, 1.0, 0.01};
    noise.motion = {1e-3, 1e-3, 1e-3};
    noise.obstacle = 0.1;
  }
  return noise;
}

SolverOptions PresetSolverOptions(Preset preset) {
  SolverOptions options;
  options.max_iterations = 2000;
  // GTSAM's relative error tolerance maps onto Ceres' function tolerance. GTSAM has no
  // parameter tolerance, so it stays tight and does not stop the solve early.
  options.function_tolerance = preset == Preset::kPaperTable ? 1e-2 : 0.1;
  options.parameter_tolerance = 1e-8;
  return options;
}

bool SolverOptions::IsValid(std::string* error) const {
  if (max_iterations < 1) {
    return FailWith(error,
                    "solver.max_iterations must be >= 1, got " + std::to_string(max_iterations));
  }
  if (num_threads < 1) {
    return FailWith(error, "solver.num_threads must be >= 1, got " + std::to_string(num_threads));
  }
  return CheckPositive("solver.function_tolerance", function_tolerance, error) &&
         CheckPositive("solver.gradient_tolerance", gradient_tolerance, error) &&
         CheckPositive("solver.parameter_tolerance", parameter_tolerance, error) &&
         CheckPositive("solver.time_budget_s", time_budget_s, error);
}

namespace {
bool CheckOffsets(const std::vector<Vec2>& offsets, std::string* error) {
  for (size_t i = 0; i < offsets.size(); ++i) {
    if (!std::isfinite(offsets[i].x_m) || !std::isfinite(offsets[i].y_m)) {
      return FailWith(error, "robot_offsets_P[" + std::to_string(i) + "] must be finite");
    }
  }
  return true;
}
}  // namespace

bool ProblemOptions::IsValid(std::string* error) const {
  return CheckPositive("time_step_s", time_step_s, error) &&
         CheckPositive("system_radius_m", system_radius_m, error) &&
         CheckPositive("max_speed_mps", max_speed_mps, error) &&
         CheckPositive("max_yaw_rate_radps", max_yaw_rate_radps, error) &&
         CheckPositive("noise.obstacle", noise.obstacle, error) &&
         CheckPositive("noise.speed_limit", noise.speed_limit, error) &&
         CheckNonNegative("safety_margin_m", safety_margin_m, error) &&
         CheckNonNegative("activation_margin_m", activation_margin_m, error) &&
         CheckNonNegative("detour_buffer_m", detour_buffer_m, error) &&
         CheckNonNegative("obstacle_tolerance_m", obstacle_tolerance_m, error) &&
         CheckNonNegative("max_penalty_rounds", max_penalty_rounds, error) &&
         CheckNonNegative("robot_radius_m", robot_radius_m, error) &&
         CheckOffsets(robot_offsets_P, error) &&
         CheckSigmas(noise.state, "state", error) &&
         CheckSigmas(noise.terminal, "terminal", error) &&
         CheckSigmas(noise.control, "control", error) && CheckSigmas(noise.motion, "motion", error);
}

bool Task::IsValid(std::string* error) const {
  if (steps < 1) return FailWith(error, "steps must be >= 1, got " + std::to_string(steps));
  if (!IsFinite(start_W)) return FailWith(error, "start must be finite");
  if (!IsFinite(goal_W)) return FailWith(error, "goal must be finite");
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    if (!std::isfinite(o.center_W.x_m) || !std::isfinite(o.center_W.y_m)) {
      return FailWith(error, "obstacles[" + std::to_string(i) + "] centre must be finite");
    }
    if (!CheckNonNegative("obstacles[" + std::to_string(i) + "].radius", o.radius_m, error)) {
      return false;
    }
  }
  return true;
}

double SegmentDistance(const Vec2& a, const Vec2& b, const Vec2& o, double* t) {
  const double ux = b.x_m - a.x_m;
  const double uy = b.y_m - a.y_m;
  const double length_sq = ux * ux + uy * uy;
  double s = 0.0;
  if (length_sq > 0.0) {
    s = ((o.x_m - a.x_m) * ux + (o.y_m - a.y_m) * uy) / length_sq;
    s = std::clamp(s, 0.0, 1.0);
  }
  if (t != nullptr) *t = s;
  return std::hypot(o.x_m - (a.x_m + s * ux), o.y_m - (a.y_m + s * uy));
}

std::vector<Pose2> ReferencePath(const Task& task) {
  std::vector<Pose2> path(static_cast<size_t>(task.steps) + 1);
  const double turn = WrapAngle(task.goal_W.yaw_rad - task.start_W.yaw_rad);
  for (int i = 0; i <= task.steps; ++i) {
    const double s = static_cast<double>(i) / task.steps;
    path[i] = {task.start_W.x_m + s * (task.goal_W.x_m - task.start_W.x_m),
               task.start_W.y_m + s * (task.goal_W.y_m - task.start_W.y_m),
               WrapAngle(task.start_W.yaw_rad + s * turn)};
  }
  return path;
}

namespace {

// The smallest clearance of any robot's disc (footprints) at pose X: distance between centres
// minus the obstacle's radius, the robot's and the margin.
double FootprintClearance(const Pose2& X, const std::vector<Obstacle>& obstacles,
                          const ProblemOptions& options) {
  double clearance = std::numeric_limits<double>::infinity();
  for (const Vec2& offset : options.robot_offsets_P) {
    const Vec2 robot = TransformPoint(X, offset);
    for (const Obstacle& o : obstacles) {
      clearance = std::min(clearance, Distance(robot, o.center_W) - o.radius_m -
                                          options.robot_radius_m - options.safety_margin_m);
    }
  }
  return clearance;
}

// With footprints, a reference pose whose robots would touch an obstacle is turned, in 5 degree
// steps all round, to the clear heading nearest the previous pose's (so the team does not swap
// a quarter turn one way for one the other way halfway through a gap), or to the heading with
// the most clearance when none is clear. The priors then pull the team into a heading that
// fits.
void TurnToFit(const std::vector<Obstacle>& obstacles, const ProblemOptions& options,
               std::vector<Pose2>* path) {
  constexpr int kSteps = 36;  // a half turn
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double step_rad = kPi / kSteps;
  for (size_t n = 1; n + 1 < path->size(); ++n) {
    Pose2& X = (*path)[n];
    if (FootprintClearance(X, obstacles, options) >= 0.0) continue;
    const double previous = (*path)[n - 1].yaw_rad;
    // Ranked by: clear (or, if none is, clearance), then the turn from the previous pose, then
    // the most clearance (which side of a gap has more room decides a first turn).
    std::array<double, 3> best = {-kInf, -kInf, -kInf};
    double best_yaw = X.yaw_rad;
    for (int k = -kSteps + 1; k <= kSteps; ++k) {
      const Pose2 turned{X.x_m, X.y_m, WrapAngle(X.yaw_rad + k * step_rad)};
      const double clearance = FootprintClearance(turned, obstacles, options);
      const double jump = std::abs(WrapAngle(turned.yaw_rad - previous));
      // Clearance to the millimetre: headings the team's symmetry makes equal stay equal.
      const double mm = std::round(1e3 * std::min(0.0, clearance));
      const std::array<double, 3> rank = {mm, -std::round(jump / step_rad), clearance};
      if (rank > best) {
        best = rank;
        best_yaw = turned.yaw_rad;
      }
    }
    X.yaw_rad = best_yaw;
  }
}

// The reference's positions: the straight line, or the detour around the obstacles.
std::vector<Pose2> RoutedReference(const Task& task, const ProblemOptions& options) {
  std::vector<Pose2> path = ReferencePath(task);
  if (!options.route_around_obstacles || task.obstacles.empty()) return path;
  // Search in the task frame T (origin at the start, x toward the goal) so that the grid turns
  // with the scenario and the reference stays invariant to rotations of the whole scenario.
  const Vec2 start = Position(task.start_W);
  const Vec2 goal = Position(task.goal_W);
  const Pose2 X_WT{start.x_m, start.y_m, std::atan2(goal.y_m - start.y_m, goal.x_m - start.x_m)};
  const Pose2 X_TW = Inverse(X_WT);
  std::vector<internal::Disc> discs;
  for (const Obstacle& o : task.obstacles) {
    discs.push_back(
        {TransformPoint(X_TW, o.center_W),
         options.system_radius_m + options.safety_margin_m + o.radius_m + options.detour_buffer_m});
  }
  const std::vector<Vec2> polyline = internal::DetourPolyline(
      {0.0, 0.0}, TransformPoint(X_TW, goal), discs, internal::DetourOptions{});
  if (polyline.size() <= 2) return path;
  const std::vector<Vec2> points = internal::ResampleByArcLength(polyline, task.steps);
  for (size_t n = 0; n < path.size(); ++n) {
    const Vec2 p_W = TransformPoint(X_WT, points[n]);
    path[n].x_m = p_W.x_m;
    path[n].y_m = p_W.y_m;
  }
  // The end points are exact, not round-tripped through the task frame.
  path.front().x_m = start.x_m;
  path.front().y_m = start.y_m;
  path.back().x_m = goal.x_m;
  path.back().y_m = goal.y_m;
  return path;
}

}  // namespace

std::vector<Pose2> PlanningReference(const Task& task, const ProblemOptions& options) {
  std::vector<Pose2> path = RoutedReference(task, options);
  if (options.route_around_obstacles && !options.robot_offsets_P.empty()) {
    TurnToFit(task.obstacles, options, &path);
  }
  return path;
}

}  // namespace haul::planner
