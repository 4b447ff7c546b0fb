#pragma once
// Receding-horizon planners of the payload centroid.
//
// A Planner is reset with a Task once per mission and then asked, at every control tick, for a
// plan from the measured centroid pose. The mission runner, the executor and the metrics only
// see this interface, so other methods (the MPC baselines) plug in beside FactorGraphPlanner.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "haul/common/se2.h"
#include "haul/planner/problem.h"

namespace haul::planner {

// Outcome of one solve.
struct SolveSummary {
  int iterations = 0;  // LM steps tried (successful or not)
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::string termination;    // e.g. "CONVERGENCE", "NO_CONVERGENCE" (iteration/time limit)
  bool usable = false;        // the solution may be executed
  double solve_time_s = 0.0;  // wall time around the solver call only
  double setup_time_s = 0.0;  // wall time spent updating the problem before the solve
  int residual_blocks = 0;
  int active_obstacle_terms = 0;  // segment terms, and with footprints the robot-disc terms
  int penalty_rounds = 0;  // extra solves with stiffened obstacle terms (see ProblemOptions)
  // Where solve_time_s went, over all penalty rounds, as the solver itself reports it (Ceres'
  // Solver::Summary; zero for a solver that does not say): preprocessing (checking the problem,
  // building the reduced program and the evaluator), residual and Jacobian evaluation, linear
  // solves (for sparse Cholesky, the first one also builds J'J's structure and orders and
  // analyses it), and the rest (the minimizer's own work, postprocessing).
  double preprocess_time_s = 0.0;
  double evaluation_time_s = 0.0;
  double linear_solve_time_s = 0.0;
  double other_solver_time_s = 0.0;
};

struct PlanRequest {
  Pose2 measured_W;  // held constant in the problem
  // Index of the waypoint the measured pose stands at. Indices >= steps mean the horizon has
  // reached the terminal state and the goal is not yet within tolerance: the planner then
  // solves a one-step horizon whose reference is the goal (see FactorGraphPlanner).
  int step = 0;
  // Duration of the first interval, C_step -> C_{step+1}. Equal to Ts in the paper's loop; in
  // the continuous loop it shrinks as the tick approaches the next waypoint. <= 0 means Ts.
  double first_interval_s = 0.0;
};

struct PlanResult {
  std::vector<Pose2> poses_W;                // C_step .. C_end, the first is the measured pose
  std::vector<CentroidVelocity> controls_W;  // U_step .. U_{end-1}; controls_W[0] is executed
  SolveSummary summary;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  // Starts a mission. Throws std::invalid_argument for an invalid task.
  virtual void Reset(const Task& task) = 0;
  virtual PlanResult Plan(const PlanRequest& request) = 0;
};

struct FactorGraphOptions {
  ProblemOptions problem;
  SolverOptions solver;
  // The state prior pulls toward the reference path (the paper's e^x). The authors' code pulled
  // toward the previous solution instead, which ratchets; true reproduces that.
  bool prior_to_previous_solution = false;
  // Keep one Ceres problem for the whole mission and update it (drop the past step, re-target
  // the costs, add or remove obstacle terms) instead of rebuilding it every solve.
  bool reuse_problem = true;
  bool IsValid(std::string* error) const;
};

// MR.CAP's factor graph solved with Ceres Levenberg-Marquardt, warm-started from the previous
// solution (poses and controls). Factors per step: pose prior, speed prior with hinge, motion
// model, segment obstacle terms for obstacles near the current estimate, and a terminal prior.
// Beyond the last step (request.step >= steps) it solves one step toward the goal with the
// reference control equal to the displacement left, so a loose terminal prior still converges.
class FactorGraphPlanner final : public Planner {
 public:
  // Throws std::invalid_argument naming the bad field.
  explicit FactorGraphPlanner(const FactorGraphOptions& options);
  ~FactorGraphPlanner() override;
  FactorGraphPlanner(const FactorGraphPlanner&) = delete;
  FactorGraphPlanner& operator=(const FactorGraphPlanner&) = delete;

  std::string_view name() const override { return "fg"; }
  void Reset(const Task& task) override;
  PlanResult Plan(const PlanRequest& request) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haul::planner
