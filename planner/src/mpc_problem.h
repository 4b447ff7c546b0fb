#pragma once
// The MPC's objective and constraints as plain functions of the decision vector
// z = [x_1 (2), ..., x_h (2), v_0 (2), ..., v_{h-1} (2)], with analytic gradients. Internal to
// the planner; tests check every gradient against numeric differentiation.

#include <vector>

#include "haul/common/se2.h"

namespace haul::planner::internal {

struct MpcObstacle {
  Vec2 center;
  double radius_m = 0.0;  // safety radius R: bubble + margin + obstacle radius
};

struct MpcStage {
  Vec2 x0;                   // measured position (fixed)
  std::vector<Vec2> x_ref;   // r_1..r_h
  Vec2 terminal_ref;         // r_T
  std::vector<Vec2> v_ref;   // v_ref,0 .. v_ref,h-1
  std::vector<double> dt_s;  // interval durations, h entries
  std::vector<MpcObstacle> obstacles;
  double w_state = 1.0, w_terminal = 1.0, w_control = 1.0, w_motion = 0.0, w_obstacle = 0.0;

  int horizon() const { return static_cast<int>(x_ref.size()); }
  int dimension() const { return 4 * horizon(); }
  int num_equalities() const { return 2 * horizon(); }
  int num_inequalities() const { return horizon() * static_cast<int>(obstacles.size()); }

  Vec2 X(const double* z, int i) const;  // i = 0..h (0 is x0)
  Vec2 V(const double* z, int i) const;  // i = 0..h-1

  // Cost; gradient (dimension() entries) when non-null. Includes the motion and obstacle
  // penalties when their weights are non-zero.
  double Cost(const double* z, double* gradient) const;
  // Motion-model residuals x_{i+1} - x_i - dt_i v_i (2 per step); jacobian row-major
  // num_equalities() x dimension() when non-null.
  void MotionResiduals(const double* z, double* result, double* jacobian) const;
  // Clearance constraints R_j - dist(segment x_{i-1}->x_i, o_j) <= 0, ordered step-major.
  void ClearanceConstraints(const double* z, double* result, double* jacobian) const;
};

}  // namespace haul::planner::internal
