#pragma once
// The centroid planning problem of MR.CAP (Jaafar, Kao, Saeedi, L-CSS 2024): what is optimised,
// how strongly each term counts, and how Ceres is asked to solve it.
//
// Variables, all in the world frame W: payload-centroid poses C_k..C_N (x_m, y_m, yaw_rad) and
// centroid velocities U_k..U_{N-1} (vx_mps, vy_mps, yaw rate radps). The motion model is the
// paper's Eq. 3, x_{n+1} = x_n + Ts * U_n, applied to position and yaw alike.
//
// Noise is given as standard deviations (sigma), like GTSAM's Diagonal::Sigmas. Residuals are
// expressed in the frame of the reference heading of their step, so a scenario rotated by any
// angle about any point has the same solution rotated, for any per-axis sigmas.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "haul/common/se2.h"

namespace haul::planner {

// A circular obstacle; radius_m == 0 is a point obstacle.
struct Obstacle {
  Vec2 center_W;
  double radius_m = 0.0;
};

struct NoiseSigmas {
  std::array<double, 3> state = {1.0, 1.0, 0.2};        // pose prior: x, y (m), yaw (rad)
  std::array<double, 3> terminal = {1e-3, 1e-3, 1e-2};  // prior on C_N toward the goal
  std::array<double, 3> control = {1.0, 1.0, 0.01};     // speed prior: vx, vy (m/s), w (rad/s)
  std::array<double, 3> motion = {1e-3, 1e-3, 1e-3};    // motion model: x, y (m), yaw (rad)
  double obstacle = 0.1;                                // obstacle factor (dimensionless)
  // Hinge of the speed factor: how stiffly the wheel-speed limit is enforced (m/s and rad/s).
  double speed_limit = 1e-3;
};

// Named noise and tolerance settings. Round trip: PresetFromName(PresetName(p)) == p.
enum class Preset {
  kPaperTable,     // Table II of the paper (variances converted to sigmas), tolerances 1e-2
  kReferenceCode,  // the authors' code defaults (sigmas as written there), tolerances 0.1
};
std::string_view PresetName(Preset preset);
// Throws std::invalid_argument naming the unknown name and the known ones.
Preset PresetFromName(std::string_view name);

enum class LinearSolver {
  kSparseNormalCholeskySuiteSparse,  // the default: SPARSE_NORMAL_CHOLESKY with SuiteSparse
  kSparseNormalCholeskyEigen,
  kDenseNormalCholesky,
  kDenseQr,
};
std::string_view LinearSolverName(LinearSolver solver);
LinearSolver LinearSolverFromName(std::string_view name);  // throws std::invalid_argument

struct SolverOptions {
  int max_iterations = 2000;
  double function_tolerance = 1e-2;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-2;
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholeskySuiteSparse;
  double time_budget_s = 1.0;  // wall-time limit of one solve
  int num_threads = 1;
  // False on success; otherwise `error` names the bad field and its value.
  bool IsValid(std::string* error) const;
};

struct ProblemOptions {
  double time_step_s = 8.0;  // Ts of the motion model (the paper's default)
  NoiseSigmas noise;
  // Radius of the bubble that covers the payload and the robots, plus the safety margin; an
  // obstacle of radius r is active while a path segment is closer than bubble + margin + r.
  double system_radius_m = 0.5;
  double safety_margin_m = 0.25;
  // An obstacle factor is built for a segment whose current estimate or reference comes within
  // this distance of the safety radius, so terms that the solve may need are present.
  double activation_margin_m = 0.5;
  // Speed limits that the speed factor's hinge enforces (from the robots' wheel limits).
  double max_speed_mps = 0.25;
  double max_yaw_rate_radps = 0.5;
  // When obstacles block the straight line, the priors' reference goes around them (grid A*
  // around discs inflated by detour_buffer_m, shortened, resampled evenly by arc length). The
  // paper always used the straight line; false reproduces that.
  bool route_around_obstacles = true;
  double detour_buffer_m = 0.1;
  // Obstacle terms are soft (weight 1 / noise.obstacle^2). When a solution still cuts into a
  // safety radius by more than obstacle_tolerance_m, the weights of the violated terms are
  // raised tenfold and the solve repeated, at most max_penalty_rounds times (an exterior
  // penalty method). 0 rounds keeps the paper's purely soft terms.
  double obstacle_tolerance_m = 1e-3;
  int max_penalty_rounds = 4;
  // Footprints (an extension of MR.CAP; empty: the paper's bubble only). With the robots'
  // offsets given, system_radius_m is the payload's own disc, and every obstacle near a step also
  // gets terms per robot disc (robot_radius_m + safety_margin_m + the obstacle's radius) at three
  // samples of the step: halfway through and at the end of its turn at C_n, and its whole drive
  // to C_{n+1} (the order the executor plays a step in). The team can then turn to fit where
  // its bubble would not.
  std::vector<Vec2> robot_offsets_P;
  double robot_radius_m = 0.0;
  bool IsValid(std::string* error) const;
};

// Preset values for the noise and for the solver tolerances and iteration limit.
NoiseSigmas PresetNoise(Preset preset);
SolverOptions PresetSolverOptions(Preset preset);

// One mission's geometric task: straight-line reference from start to goal in `steps` steps.
struct Task {
  Pose2 start_W;
  Pose2 goal_W;
  int steps = 20;
  std::vector<Obstacle> obstacles;
  // False on success; otherwise `error` names the bad field.
  bool IsValid(std::string* error) const;
};

// The paper's reference ("initial") path: N+1 poses evenly spaced on the start-goal line, with
// the heading interpolated the short way from the start heading to the goal heading (the
// authors' code overwrote every heading with the start heading and ignored the goal's).
std::vector<Pose2> ReferencePath(const Task& task);

// Distance from `point` to the segment [a, b]; `t` (optional) receives the segment parameter
// of the closest point, in [0, 1]. A degenerate segment is its point a.
double SegmentDistance(const Vec2& a, const Vec2& b, const Vec2& point, double* t = nullptr);

// The reference the planner's priors pull toward: ReferencePath(task), or, when obstacles block
// it and options.route_around_obstacles is set, the detour described at ProblemOptions. Same
// headings as ReferencePath, except with footprints (and route_around_obstacles): a pose whose
// robots would touch an obstacle is turned, in 5 degree steps, to the clear heading nearest the
// previous pose's.
std::vector<Pose2> PlanningReference(const Task& task, const ProblemOptions& options);

// World-frame centroid velocity, the control variable U_n.
struct CentroidVelocity {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

}  // namespace haul::planner
