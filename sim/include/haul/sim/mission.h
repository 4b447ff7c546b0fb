#pragma once
// Runs one whole mission offline: planner -> per-robot mapping -> kinematic team simulation,
// in process, with no DDS and no waiting, so a method can be measured.
//
// Step loop (the paper's): at waypoint k, plan from the measured payload pose over the
// shrinking horizon k..N, execute U_k for Ts (pivot, rotate the payload, pivot, translate),
// measure, repeat. Continuous loop: the same, but a re-plan every tick_s with the first interval
// shrinking to the next waypoint. Both stop as soon as the centroid is within the goal
// tolerance; after the terminal step they keep re-planning one step to the goal, up to
// loop.max_extra_steps times, so the stop is "goal reached", not a fixed count.

#include <functional>
#include <vector>

#include "haul/common/se2.h"
#include "haul/planner/planner.h"
#include "haul/sim/scenario.h"

namespace haul::sim {

struct MissionResult {
  std::vector<Pose2> path_W;                  // executed centroid pose at every re-plan + end
  std::vector<std::vector<Vec2>> robots_W;    // robot positions at the same samples
  // Robot positions every Executor::kTraceStepS of driving (and at the start): the arcs and
  // drives between re-plans, for the footprints' clearance.
  std::vector<std::vector<Vec2>> robots_trace_W;
  std::vector<Pose2> reference_W;             // the initial straight-line path, N+1 poses
  std::vector<planner::SolveSummary> solves;  // one per re-plan
  bool reached_goal = false;
  double sim_time_s = 0.0;
  double mapping_time_s = 0.0;  // wall time in the per-robot mapping only
  double reset_time_s = 0.0;    // wall time of Planner::Reset (reference path, detour search)
};

// Called after every re-plan with the number done so far (for progress output).
using ProgressFn = std::function<void(int replans_done, const Pose2& X_WP)>;

// Throws std::invalid_argument if the scenario is inconsistent.
MissionResult RunMission(const Scenario& scenario, planner::Planner& planner,
                         const ProgressFn& progress = nullptr);

// Executes one centroid control for `duration_s` on the simulated team: rotation phase (pivot
// to tangents, arcs), then translation phase (pivot to the travel direction, drive). Every
// phase is slowed by the team's common saturation factor, so no wheel exceeds its limit and the
// formation stays rigid. Exposed for tests and the mapping benchmark.
class Executor {
 public:
  explicit Executor(const std::vector<planner::RobotSpec>& robots);
  void Execute(const planner::CentroidVelocity& u_W, double duration_s, TeamSim* sim);
  // Wall time spent in the per-robot mapping (MapRotation / MapTranslation) so far.
  double mapping_time_s() const { return mapping_time_s_; }
  // Robot positions at the start (Trace) and about every kTraceStepS of driving since (in whole
  // simulation sub-steps).
  static constexpr double kTraceStepS = 0.25;
  void Trace(const TeamSim& sim);
  const std::vector<std::vector<Vec2>>& trace() const { return trace_; }

 private:
  void PivotTo(TeamSim* sim);
  double PivotDuration(const TeamSim& sim);
  void Settle(TeamSim* sim);
  void DriveMotions(double duration_s, TeamSim* sim);

  std::vector<planner::RobotSpec> robots_;
  std::vector<planner::RobotMotion> motions_;
  std::vector<double> headings_;
  std::vector<planner::WheelSpeeds> wheels_;
  double mapping_time_s_ = 0.0;
  std::vector<std::vector<Vec2>> trace_;
};

}  // namespace haul::sim
