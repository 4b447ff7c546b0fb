#pragma once
// The paper's baselines: model predictive control of the payload centroid on NLopt, with the
// same reduced model (x_{n+1} = x_n + Ts v_n, world frame), reference path, obstacle metric and
// executor as the factor graph (see mrcap-reference.md section 6; the authors never published
// their MPC code, so this is the formulation the paper implies, built as carefully as ours).
//
// Decision variables over a receding horizon of h steps: positions x_1..x_h and velocities
// v_0..v_{h-1} (x_0 is the measured pose, held fixed). Cost:
//   sum_i w_x |x_i - r_i|^2 + w_T |x_h - r_T|^2 + sum_i w_u |v_i - v_ref,i|^2
// MPC-C adds the motion model as equality constraints and obstacle clearance of every segment
// x_{i-1} -> x_i as inequality constraints (distance >= R + obstacle radius). MPC-P puts the
// same terms in the cost: w_m |x_{i+1} - x_i - dt v_i|^2 and w_o ((1 - d/R)_+)^2.
// Solvers: G = NLOPT_AUGLAG around a gradient-based local optimiser (analytic gradients),
// GF = NLOPT_LN_COBYLA. Time is measured around nlopt_optimize only.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "haul/planner/planner.h"

namespace haul::planner {

enum class MpcFormulation { kConstrained, kPenalty };
enum class MpcAlgorithm {
  kGradient,      // NLOPT_AUGLAG + local optimiser (MpcOptions::local_optimizer)
  kGradientFree,  // NLOPT_LN_COBYLA (handles the constraints itself)
};
enum class MpcLocalOptimizer { kLbfgs, kSlsqp, kMma };
// Where the terminal term pulls: the reference pose at k+h, or the mission goal. The paper is
// ambiguous; both are offered.
enum class MpcTerminalTarget { kReferenceAtHorizon, kGoal };

struct MpcWeights {
  double state = 1.0;     // w_x, 1/m^2
  double terminal = 1e3;  // w_T, 1/m^2
  double control = 1e-3;  // w_u, s^2/m^2
  double motion = 0.1;    // w_m, 1/m^2 (penalty formulation only)
  double obstacle = 1.0;  // w_o (penalty formulation only)
};

struct MpcOptions {
  MpcFormulation formulation = MpcFormulation::kConstrained;
  MpcAlgorithm algorithm = MpcAlgorithm::kGradient;
  // MMA, because on Experiment 1's overlapping safety discs AUGLAG + L-BFGS ends in FAILURE
  // and halts the mission, and AUGLAG + SLSQP runs away (both measured); MMA reaches the goal.
  MpcLocalOptimizer local_optimizer = MpcLocalOptimizer::kMma;
  MpcTerminalTarget terminal_target = MpcTerminalTarget::kReferenceAtHorizon;
  int horizon_steps = 2;  // h (the paper's 2)
  MpcWeights weights;
  double relative_tolerance = 1e-4;    // on x and f
  double absolute_tolerance = 1e-4;    // on f
  double constraint_tolerance = 1e-4;  // m (equality) and m (clearance)
  int max_evaluations = 2000;          // the paper's iteration budget
  double time_budget_s = 1.0;          // wall-time limit of one solve
  // Shared with the factor graph: Ts, bubble radius, obstacle activation, reference routing.
  ProblemOptions problem;
  bool IsValid(std::string* error) const;
};

// Options for "mpc-c-g", "mpc-c-gf", "mpc-p-g", "mpc-p-gf" with the paper's Table II weights
// and tolerances (MPC-C: w_x 1, w_T 1e3, w_u 1e-3, tol 1e-4; MPC-P: w_x = w_T = w_u = 1,
// motion 0.1, obstacle 1, tol 1e-2), over `problem`. Throws std::invalid_argument for any
// other name.
MpcOptions MpcPresetOptions(std::string_view method, const ProblemOptions& problem);
// The four names above.
std::vector<std::string> MpcMethods();

class MpcPlanner final : public Planner {
 public:
  // `method` is the name reported by name() (e.g. "mpc-c-g"). Throws std::invalid_argument
  // naming the bad option.
  MpcPlanner(std::string method, const MpcOptions& options);
  ~MpcPlanner() override;
  MpcPlanner(const MpcPlanner&) = delete;
  MpcPlanner& operator=(const MpcPlanner&) = delete;

  std::string_view name() const override;
  void Reset(const Task& task) override;
  PlanResult Plan(const PlanRequest& request) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haul::planner
