#include "haul/planner/planner.h"

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "factors.h"

namespace haul::planner {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

ceres::Solver::Options MakeCeresOptions(const SolverOptions& in) {
  ceres::Solver::Options out;
  out.minimizer_type = ceres::TRUST_REGION;
  out.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  switch (in.linear_solver) {
    case LinearSolver::kSparseNormalCholeskySuiteSparse:
      out.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      out.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      break;
    case LinearSolver::kSparseNormalCholeskyEigen:
      out.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      out.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
      break;
    case LinearSolver::kDenseNormalCholesky:
      out.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
      break;
    case LinearSolver::kDenseQr:
      out.linear_solver_type = ceres::DENSE_QR;
      break;
  }
  out.max_num_iterations = in.max_iterations;
  out.function_tolerance = in.function_tolerance;
  out.gradient_tolerance = in.gradient_tolerance;
  out.parameter_tolerance = in.parameter_tolerance;
  out.max_solver_time_in_seconds = in.time_budget_s;
  out.num_threads = in.num_threads;
  out.logging_type = ceres::SILENT;
  out.minimizer_progress_to_stdout = false;
  return out;
}

// Ceres' own account of one solve, added to `summary`.
void AddBreakdown(const ceres::Solver::Summary& ceres_summary, SolveSummary* summary) {
  const double evaluation = ceres_summary.residual_evaluation_time_in_seconds +
                            ceres_summary.jacobian_evaluation_time_in_seconds;
  summary->preprocess_time_s += ceres_summary.preprocessor_time_in_seconds;
  summary->evaluation_time_s += evaluation;
  summary->linear_solve_time_s += ceres_summary.linear_solver_time_in_seconds;
  summary->other_solver_time_s +=
      std::max(0.0, ceres_summary.minimizer_time_in_seconds - evaluation -
                        ceres_summary.linear_solver_time_in_seconds) +
      ceres_summary.postprocessor_time_in_seconds;
}

}  // namespace

bool FactorGraphOptions::IsValid(std::string* error) const {
  return problem.IsValid(error) && solver.IsValid(error);
}

struct FactorGraphPlanner::Impl {
  explicit Impl(const FactorGraphOptions& o)
      : options(o), ceres_options(MakeCeresOptions(o.solver)) {}

  void Reset(const Task& new_task);
  int Steps() const { return task.steps; }
  double* PoseBlock(int n) { return &poses[3 * static_cast<size_t>(n)]; }
  double* ControlBlock(int n) { return &controls[3 * static_cast<size_t>(n)]; }
  Pose2 PoseAt(int n) const {
    const double* p = &poses[3 * static_cast<size_t>(n)];
    return {p[0], p[1], p[2]};
  }
  double SafetyRadius(const Obstacle& o) const {
    return options.problem.system_radius_m + options.problem.safety_margin_m + o.radius_m;
  }
  bool ObstacleActive(int n, const Obstacle& o) const;
  // Footprint terms per (step, obstacle) slot: one per robot and sample (ProblemOptions).
  static constexpr size_t kFootprintSamples = 3;
  size_t FootprintTerms() const {
    return options.problem.robot_offsets_P.size() * kFootprintSamples;
  }
  void SetFootprintCost(size_t term);
  double RobotSafetyRadius(const Obstacle& o) const {
    return options.problem.robot_radius_m + options.problem.safety_margin_m + o.radius_m;
  }
  void SyncFootprint(int n, size_t slot, bool active);
  void SyncStepTerm(bool active, int n, ceres::CostFunction* cost, ceres::ResidualBlockId* id);
  bool StiffenViolatedFootprints();
  void StartProblem(int first);
  void DropStepsBefore(int first);
  void SyncStep(int n, double dt_s, const std::array<double, 3>& reference_control);
  void SyncObstacles(int n);
  void SyncStatePriors(int first);
  void SyncProblem(const PlanRequest& request, int first, bool settling);
  void Solve(SolveSummary* summary);
  bool StiffenViolatedObstacles();
  PlanResult Extract(int first, const SolveSummary& summary) const;

  FactorGraphOptions options;
  ceres::Solver::Options ceres_options;
  Task task;
  std::vector<Pose2> reference;
  std::vector<std::array<double, 3>> reference_controls;
  std::vector<double> poses;     // 3 (N + 1): the warm start and, after a solve, the solution
  std::vector<double> controls;  // 3 N
  std::vector<Pose2> prior_targets;
  // Cost functions are owned here and re-targeted each solve, so a step allocates no functors.
  std::vector<internal::PosePriorCost> pose_priors;
  std::vector<internal::SpeedCost> speed_costs;
  std::vector<internal::MotionCost> motion_costs;
  std::vector<internal::ObstacleSegmentCost> obstacle_costs;  // N x obstacles
  std::vector<internal::RobotObstacleCost> robot_costs;       // (N x obstacles) x FootprintTerms
  // The problem and the residual blocks it holds (nullptr = absent). With reuse_problem it
  // lives for the whole mission and is updated; otherwise it is rebuilt every solve.
  std::unique_ptr<ceres::Problem> problem;
  int built_first = -1;
  std::vector<ceres::ResidualBlockId> prior_ids, speed_ids, motion_ids, obstacle_ids, robot_ids;
};

void FactorGraphPlanner::Impl::Reset(const Task& new_task) {
  std::string error;
  if (!new_task.IsValid(&error)) throw std::invalid_argument("FactorGraphPlanner: " + error);
  task = new_task;
  const int N = task.steps;
  const double Ts = options.problem.time_step_s;
  reference = PlanningReference(task, options.problem);
  reference_controls.assign(N, {0.0, 0.0, 0.0});
  poses.assign(3 * static_cast<size_t>(N + 1), 0.0);
  controls.assign(3 * static_cast<size_t>(N), 0.0);
  for (int n = 0; n <= N; ++n) {
    PoseBlock(n)[0] = reference[n].x_m;
    PoseBlock(n)[1] = reference[n].y_m;
    PoseBlock(n)[2] = reference[n].yaw_rad;
  }
  for (int n = 0; n < N; ++n) {
    const Pose2& a = reference[n];
    const Pose2& b = reference[n + 1];
    reference_controls[n] = {(b.x_m - a.x_m) / Ts, (b.y_m - a.y_m) / Ts,
                             WrapAngle(b.yaw_rad - a.yaw_rad) / Ts};
    std::copy(reference_controls[n].begin(), reference_controls[n].end(), ControlBlock(n));
  }
  prior_targets = reference;
  // The cost functions are not copyable: build fresh vectors in place.
  pose_priors = std::vector<internal::PosePriorCost>(N + 1);
  speed_costs = std::vector<internal::SpeedCost>(N);
  motion_costs = std::vector<internal::MotionCost>(N);
  obstacle_costs =
      std::vector<internal::ObstacleSegmentCost>(static_cast<size_t>(N) * task.obstacles.size());
  robot_costs = std::vector<internal::RobotObstacleCost>(obstacle_costs.size() * FootprintTerms());
  problem.reset();
}

bool FactorGraphPlanner::Impl::ObstacleActive(int n, const Obstacle& o) const {
  double reach = SafetyRadius(o);
  for (const Vec2& offset : options.problem.robot_offsets_P) {
    reach = std::max(reach, Norm(offset) + RobotSafetyRadius(o));
  }
  reach += options.problem.activation_margin_m;
  const double d_estimate =
      SegmentDistance(Position(PoseAt(n)), Position(PoseAt(n + 1)), o.center_W, nullptr);
  const double d_reference =
      SegmentDistance(Position(reference[n]), Position(reference[n + 1]), o.center_W, nullptr);
  return std::min(d_estimate, d_reference) < reach;
}

void FactorGraphPlanner::Impl::StartProblem(int first) {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = options.reuse_problem;
  problem = std::make_unique<ceres::Problem>(problem_options);
  built_first = first;
  const int N = Steps();
  prior_ids.assign(N + 1, nullptr);
  speed_ids.assign(N, nullptr);
  motion_ids.assign(N, nullptr);
  obstacle_ids.assign(static_cast<size_t>(N) * task.obstacles.size(), nullptr);
  robot_ids.assign(obstacle_ids.size() * FootprintTerms(), nullptr);
}

// Removing a step's blocks also removes every residual on them.
void FactorGraphPlanner::Impl::DropStepsBefore(int first) {
  const size_t M = task.obstacles.size();
  for (int n = built_first; n < first; ++n) {
    if (problem->HasParameterBlock(ControlBlock(n))) problem->RemoveParameterBlock(ControlBlock(n));
    if (problem->HasParameterBlock(PoseBlock(n))) problem->RemoveParameterBlock(PoseBlock(n));
    speed_ids[n] = motion_ids[n] = prior_ids[n] = nullptr;
    std::fill(obstacle_ids.begin() + n * M, obstacle_ids.begin() + (n + 1) * M, nullptr);
    const size_t K = M * FootprintTerms();
    std::fill(robot_ids.begin() + n * K, robot_ids.begin() + (n + 1) * K, nullptr);
  }
  built_first = first;
}

void FactorGraphPlanner::Impl::SyncStep(int n, double dt_s,
                                        const std::array<double, 3>& reference_control) {
  const ProblemOptions& p = options.problem;
  const double frame_yaw = reference[n].yaw_rad;
  speed_costs[n].Set(reference_control, frame_yaw, p.noise.control,
                     {p.max_speed_mps, p.max_yaw_rate_radps, p.noise.speed_limit});
  motion_costs[n].Set(dt_s, frame_yaw, p.noise.motion);
  if (speed_ids[n] == nullptr) {
    speed_ids[n] = problem->AddResidualBlock(&speed_costs[n], nullptr, ControlBlock(n));
  }
  if (motion_ids[n] == nullptr) {
    motion_ids[n] = problem->AddResidualBlock(&motion_costs[n], nullptr, PoseBlock(n),
                                              ControlBlock(n), PoseBlock(n + 1));
  }
  SyncObstacles(n);
}

void FactorGraphPlanner::Impl::SyncObstacles(int n) {
  for (size_t o = 0; o < task.obstacles.size(); ++o) {
    const Obstacle& obstacle = task.obstacles[o];
    const size_t slot = n * task.obstacles.size() + o;
    const bool active = ObstacleActive(n, obstacle);
    // Every solve starts from the preset's weight; penalty rounds stiffen it afresh.
    obstacle_costs[slot].Set(obstacle.center_W, SafetyRadius(obstacle),
                             options.problem.noise.obstacle);
    SyncStepTerm(active, n, &obstacle_costs[slot], &obstacle_ids[slot]);
    SyncFootprint(n, slot, active);
  }
}

// Term `term` (of slot term / FootprintTerms()) at the preset's weight.
void FactorGraphPlanner::Impl::SetFootprintCost(size_t term) {
  static constexpr internal::RobotObstacleCost::Sample kSamples[kFootprintSamples] = {
      {0.5, false}, {1.0, false}, {1.0, true}};
  const size_t slot = term / FootprintTerms(), k = term % FootprintTerms();
  const Obstacle& obstacle = task.obstacles[slot % task.obstacles.size()];
  robot_costs[term].Set(obstacle.center_W, RobotSafetyRadius(obstacle),
                        options.problem.noise.obstacle,
                        options.problem.robot_offsets_P[k / kFootprintSamples],
                        kSamples[k % kFootprintSamples]);
}

// The slot's robot-disc terms follow the slot's activity, like its segment term.
void FactorGraphPlanner::Impl::SyncFootprint(int n, size_t slot, bool active) {
  for (size_t k = 0; k < FootprintTerms(); ++k) {
    const size_t term = slot * FootprintTerms() + k;
    SetFootprintCost(term);
    SyncStepTerm(active, n, &robot_costs[term], &robot_ids[term]);
  }
}

// Puts `cost` on C_n, C_{n+1} into the problem when `active`, takes it out when not.
void FactorGraphPlanner::Impl::SyncStepTerm(bool active, int n, ceres::CostFunction* cost,
                                            ceres::ResidualBlockId* id) {
  if (active && *id == nullptr) {
    *id = problem->AddResidualBlock(cost, nullptr, PoseBlock(n), PoseBlock(n + 1));
  } else if (!active && *id != nullptr) {
    problem->RemoveResidualBlock(*id);
    *id = nullptr;
  }
}

void FactorGraphPlanner::Impl::SyncStatePriors(int first) {
  const int N = Steps();
  for (int n = first + 1; n < N; ++n) {
    pose_priors[n].Set(prior_targets[n], options.problem.noise.state);
    if (prior_ids[n] == nullptr) {
      prior_ids[n] = problem->AddResidualBlock(&pose_priors[n], nullptr, PoseBlock(n));
    }
  }
  pose_priors[N].Set(task.goal_W, options.problem.noise.terminal);
  if (prior_ids[N] == nullptr) {
    prior_ids[N] = problem->AddResidualBlock(&pose_priors[N], nullptr, PoseBlock(N));
  }
}

// Makes the problem hold exactly the horizon first..N, with C_first constant.
void FactorGraphPlanner::Impl::SyncProblem(const PlanRequest& request, int first, bool settling) {
  if (!options.reuse_problem || problem == nullptr || first < built_first) StartProblem(first);
  DropStepsBefore(first);
  if (prior_ids[first] != nullptr) {
    problem->RemoveResidualBlock(prior_ids[first]);
    prior_ids[first] = nullptr;
  }
  double* C_first = PoseBlock(first);
  if (!problem->HasParameterBlock(C_first)) problem->AddParameterBlock(C_first, 3);
  problem->SetParameterBlockConstant(C_first);
  const double Ts = options.problem.time_step_s;
  const double first_dt = request.first_interval_s > 0.0 ? request.first_interval_s : Ts;
  for (int n = first; n < Steps(); ++n) {
    std::array<double, 3> u_ref = reference_controls[n];
    if (settling) {
      const Pose2& X = request.measured_W;
      u_ref = {(task.goal_W.x_m - X.x_m) / first_dt, (task.goal_W.y_m - X.y_m) / first_dt,
               WrapAngle(task.goal_W.yaw_rad - X.yaw_rad) / first_dt};
    }
    SyncStep(n, n == first ? first_dt : Ts, u_ref);
  }
  SyncStatePriors(first);
}

PlanResult FactorGraphPlanner::Impl::Extract(int first, const SolveSummary& summary) const {
  PlanResult result;
  result.summary = summary;
  for (int n = first; n <= Steps(); ++n) result.poses_W.push_back(PoseAt(n));
  for (int n = first; n < Steps(); ++n) {
    const double* u = &controls[3 * static_cast<size_t>(n)];
    result.controls_W.push_back({u[0], u[1], u[2]});
  }
  return result;
}

FactorGraphPlanner::FactorGraphPlanner(const FactorGraphOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("FactorGraphPlanner: " + error);
  impl_ = std::make_unique<Impl>(options);
}

FactorGraphPlanner::~FactorGraphPlanner() = default;

void FactorGraphPlanner::Reset(const Task& task) { impl_->Reset(task); }

PlanResult FactorGraphPlanner::Plan(const PlanRequest& request) {
  Impl& m = *impl_;
  if (m.reference.empty()) throw std::logic_error("FactorGraphPlanner: Plan before Reset");
  const auto setup_start = Clock::now();
  const int N = m.Steps();
  // Past the last step the horizon is the single step N-1 -> N, re-anchored at the measured pose.
  const bool settling = request.step >= N;
  const int first = std::clamp(request.step, 0, N - 1);
  double* C_first = m.PoseBlock(first);
  C_first[0] = request.measured_W.x_m;
  C_first[1] = request.measured_W.y_m;
  C_first[2] = request.measured_W.yaw_rad;
  if (m.options.prior_to_previous_solution) {
    for (int n = first + 1; n <= N; ++n) m.prior_targets[n] = m.PoseAt(n);
  }
  m.SyncProblem(request, first, settling);
  SolveSummary summary;
  summary.residual_blocks = m.problem->NumResidualBlocks();
  summary.active_obstacle_terms = static_cast<int>(
      m.obstacle_ids.size() - std::count(m.obstacle_ids.begin(), m.obstacle_ids.end(), nullptr) +
      m.robot_ids.size() - std::count(m.robot_ids.begin(), m.robot_ids.end(), nullptr));
  summary.setup_time_s = SecondsSince(setup_start);

  m.Solve(&summary);
  return m.Extract(first, summary);
}

// One LM solve, then penalty rounds while obstacle terms are still violated. Times, iterations
// and the final cost cover all rounds; the initial cost is the first round's.
void FactorGraphPlanner::Impl::Solve(SolveSummary* summary) {
  for (int round = 0;; ++round) {
    ceres::Solver::Summary ceres_summary;
    const auto solve_start = Clock::now();
    ceres::Solve(ceres_options, problem.get(), &ceres_summary);
    summary->solve_time_s += SecondsSince(solve_start);
    AddBreakdown(ceres_summary, summary);
    // Ceres lists iteration 0 (the initial evaluation) too; count only the LM steps tried.
    summary->iterations += static_cast<int>(ceres_summary.iterations.size()) - 1;
    if (round == 0) summary->initial_cost = ceres_summary.initial_cost;
    summary->final_cost = ceres_summary.final_cost;
    summary->termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
    summary->usable = ceres_summary.IsSolutionUsable();
    summary->penalty_rounds = round;
    if (!summary->usable || round >= options.problem.max_penalty_rounds) return;
    const bool segments = StiffenViolatedObstacles();
    if (!StiffenViolatedFootprints() && !segments) return;
    // With footprints (point terms, not segments) a stiff obstacle term could buy a step beyond
    // the speed limit that jumps a robot over a disc; the hinges stiffen with the obstacles.
    if (FootprintTerms() == 0) continue;
    for (int n = built_first; n < Steps(); ++n) speed_costs[n].StiffenLimits(10.0);
  }
}

// A violated active term is stiffened; a violated inactive one (the solve moved the path
// toward it) is added. True when anything changed.
bool FactorGraphPlanner::Impl::StiffenViolatedObstacles() {
  bool changed = false;
  const size_t M = task.obstacles.size();
  for (size_t slot = built_first * M; slot < obstacle_ids.size(); ++slot) {
    const int n = static_cast<int>(slot / M);
    internal::ObstacleSegmentCost& cost = obstacle_costs[slot];
    if (cost.Intrusion(PoseBlock(n), PoseBlock(n + 1)) <= options.problem.obstacle_tolerance_m) {
      continue;
    }
    if (obstacle_ids[slot] == nullptr) {
      obstacle_ids[slot] =
          problem->AddResidualBlock(&cost, nullptr, PoseBlock(n), PoseBlock(n + 1));
    } else {
      cost.Stiffen(10.0);
    }
    changed = true;
  }
  return changed;
}

// The same for the robot-disc terms: a violated active term is stiffened, a violated inactive
// one (the solve moved a robot toward a far obstacle) is added, with its cost set first.
bool FactorGraphPlanner::Impl::StiffenViolatedFootprints() {
  bool changed = false;
  const size_t M = task.obstacles.size();
  const size_t per_step = M * FootprintTerms();
  for (size_t term = built_first * per_step; term < robot_ids.size(); ++term) {
    const int n = static_cast<int>(term / per_step);
    internal::RobotObstacleCost& cost = robot_costs[term];
    if (robot_ids[term] == nullptr) SetFootprintCost(term);
    if (cost.Intrusion(PoseBlock(n), PoseBlock(n + 1)) <= options.problem.obstacle_tolerance_m) {
      continue;
    }
    if (robot_ids[term] == nullptr) {
      robot_ids[term] = problem->AddResidualBlock(&cost, nullptr, PoseBlock(n), PoseBlock(n + 1));
    } else {
      cost.Stiffen(10.0);
    }
    changed = true;
  }
  return changed;
}

}  // namespace haul::planner
