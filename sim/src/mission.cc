#include "haul/sim/mission.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <stdexcept>

namespace haul::sim {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kMinTurnRad = 1e-7;         // smaller payload rotations are not executed
constexpr double kMinTravelM = 1e-9;         // smaller translations are not executed
constexpr double kPivotSpeedFraction = 0.5;  // pivots run at half the wheel limit
constexpr double kPivotToleranceRad = 1e-6;
constexpr int kMaxPivotPasses = 4;
// Settling: wheels held at zero in these steps until each turns slower than this fraction of
// its limit, at most this long.
constexpr double kSettleStepS = 0.01;
constexpr double kSettledFraction = 1e-4;
constexpr double kMaxSettleS = 3.0;

double PivotRateLimit(const planner::RobotSpec& r) {
  return kPivotSpeedFraction * r.wheel_radius_m * r.max_wheel_speed_radps /
         (0.5 * r.wheel_separation_m);
}

void Record(const TeamSim& sim, MissionResult* result) {
  result->path_W.push_back(sim.payload_W());
  std::vector<Vec2> positions;
  positions.reserve(sim.robots_W().size());
  for (const Pose2& X : sim.robots_W()) positions.push_back(Position(X));
  result->robots_W.push_back(std::move(positions));
}

}  // namespace

Executor::Executor(const std::vector<planner::RobotSpec>& robots)
    : robots_(robots), motions_(robots.size()), headings_(robots.size()), wheels_(robots.size()) {}

void Executor::Execute(const planner::CentroidVelocity& u_W, double duration_s, TeamSim* sim) {
  if (std::abs(u_W.yaw_rate_radps * duration_s) > kMinTurnRad) {
    const auto start = Clock::now();
    planner::MapRotation(sim->payload_W().yaw_rad, u_W.yaw_rate_radps, robots_, &motions_);
    mapping_time_s_ += std::chrono::duration<double>(Clock::now() - start).count();
    PivotTo(sim);
    DriveMotions(duration_s, sim);
  }
  const Vec2 v{u_W.vx_mps, u_W.vy_mps};
  if (Norm(v) * duration_s > kMinTravelM) {
    for (size_t i = 0; i < robots_.size(); ++i) headings_[i] = sim->robots_W()[i].yaw_rad;
    const auto start = Clock::now();
    planner::MapTranslation(v, headings_, &motions_);
    mapping_time_s_ += std::chrono::duration<double>(Clock::now() - start).count();
    PivotTo(sim);
    DriveMotions(duration_s, sim);
  }
}

// All robots pivot in place together, each at its own rate, so they finish at the same time.
// Repeated while motor lag leaves a residual heading error. With lagging motors every pass
// starts from stopped wheels: a wheel still spinning from the last phase would turn its robot
// on after the heading was measured, and robots that pivoted opposite ways (a half turn, read
// as +pi by one and -pi by another) would then drive off in diverging directions.
void Executor::PivotTo(TeamSim* sim) {
  for (int pass = 0; pass < kMaxPivotPasses; ++pass) {
    double duration = PivotDuration(*sim);
    if (duration * PivotRateLimit(robots_[0]) < kPivotToleranceRad) return;
    if (pass == 0) {  // a pivot is due: from stopped wheels, the headings measured again
      Settle(sim);
      duration = PivotDuration(*sim);
    }
    for (size_t i = 0; i < robots_.size(); ++i) {
      wheels_[i] = planner::WheelSpeedsFromTwist({0.0, headings_[i] / duration}, robots_[i]);
    }
    sim->Drive(wheels_, duration);
    Settle(sim);
  }
}

// Each robot's turn to its motion's heading into headings_; the pivot's duration at the rates.
double Executor::PivotDuration(const TeamSim& sim) {
  double duration = 0.0;
  for (size_t i = 0; i < robots_.size(); ++i) {
    headings_[i] = WrapAngle(motions_[i].heading_W_rad - sim.robots_W()[i].yaw_rad);
    duration = std::max(duration, std::abs(headings_[i]) / PivotRateLimit(robots_[i]));
  }
  return duration;
}

// Holds every wheel at zero until it has stopped, as a robot waits for its encoders to read
// zero before the next phase. Nothing to wait for with ideal motors.
void Executor::Settle(TeamSim* sim) {
  if (sim->options().motor_time_constant_s <= 0.0) return;
  std::vector<planner::WheelSpeeds> zero(robots_.size());
  const auto stopped = [&] {
    for (size_t i = 0; i < robots_.size(); ++i) {
      const planner::WheelSpeeds& w = sim->wheel_speeds()[i];
      const double limit = kSettledFraction * robots_[i].max_wheel_speed_radps;
      if (std::abs(w.left_radps) > limit || std::abs(w.right_radps) > limit) return false;
    }
    return true;
  };
  for (double t = 0.0; t < kMaxSettleS && !stopped(); t += kSettleStepS) {
    sim->Drive(zero, kSettleStepS);
  }
}

void Executor::DriveMotions(double duration_s, TeamSim* sim) {
  const double factor = planner::TeamSaturationFactor(motions_, robots_);
  for (size_t i = 0; i < robots_.size(); ++i) {
    const Twist2& t = motions_[i].twist;
    wheels_[i] = planner::WheelSpeedsFromTwist({t.linear_mps / factor, t.angular_radps / factor},
                                               robots_[i]);
  }
  // Chunks of whole sub-steps, so tracing does not change the integration.
  const double dt_s = sim->options().dt_s;
  const double chunk_max_s = dt_s * std::max(1.0, std::round(kTraceStepS / dt_s));
  const double total_s = duration_s * factor;
  for (double done_s = 0.0; done_s < total_s - 1e-12;) {
    const double chunk_s = std::min(chunk_max_s, total_s - done_s);
    sim->Drive(wheels_, chunk_s);
    done_s += chunk_s;
    Trace(*sim);
  }
}

void Executor::Trace(const TeamSim& sim) {
  std::vector<Vec2> positions;
  for (const Pose2& X : sim.robots_W()) positions.push_back(Position(X));
  trace_.push_back(std::move(positions));
}

namespace {

struct LoopState {
  int replans = 0;
  double model_time_s = 0.0;  // time along the plan's motion model (pivots excluded)
};

// The request for the next re-plan and how long its first control is executed.
planner::PlanRequest NextRequest(const Scenario& s, const LoopState& state, const Pose2& X,
                                 double* duration_s) {
  const double Ts = s.planner.problem.time_step_s;
  const int N = s.task.steps;
  if (s.loop.mode == LoopMode::kStep) {
    *duration_s = Ts;
    return {X, state.replans, Ts};
  }
  const int step = static_cast<int>(std::floor(state.model_time_s / Ts + 1e-9));
  if (step >= N) {
    *duration_s = s.loop.tick_s;
    return {X, step, s.loop.tick_s};
  }
  const double to_waypoint = (step + 1) * Ts - state.model_time_s;
  *duration_s = std::min(s.loop.tick_s, to_waypoint);
  return {X, step, to_waypoint};
}

// In double and clamped: a scenario built in code need not have passed the loader's bounds.
int MaxReplans(const Scenario& s) {
  const double per_step = s.loop.mode == LoopMode::kStep
                              ? 1.0
                              : std::ceil(s.planner.problem.time_step_s / s.loop.tick_s - 1e-9);
  const double replans = s.task.steps * per_step + s.loop.max_extra_steps;
  return replans >= static_cast<double>(INT_MAX) ? INT_MAX : static_cast<int>(replans);
}

}  // namespace

MissionResult RunMission(const Scenario& scenario, planner::Planner& planner,
                         const ProgressFn& progress) {
  TeamSim sim(scenario.robots, scenario.task.start_W, scenario.sim);
  Executor executor(scenario.robots);
  executor.Trace(sim);
  MissionResult result;
  const auto reset_start = Clock::now();
  planner.Reset(scenario.task);
  result.reset_time_s = std::chrono::duration<double>(Clock::now() - reset_start).count();
  result.reference_W = planner::ReferencePath(scenario.task);
  Record(sim, &result);
  const Vec2 goal = Position(scenario.task.goal_W);
  const int max_replans = MaxReplans(scenario);
  LoopState state;
  while (Distance(Position(sim.payload_W()), goal) > scenario.loop.goal_tolerance_m &&
         state.replans < max_replans) {
    double duration_s = 0.0;
    const planner::PlanRequest request = NextRequest(scenario, state, sim.payload_W(), &duration_s);
    const planner::PlanResult plan = planner.Plan(request);
    result.solves.push_back(plan.summary);
    ++state.replans;
    if (!plan.summary.usable || plan.controls_W.empty()) break;
    executor.Execute(plan.controls_W.front(), duration_s, &sim);
    state.model_time_s += duration_s;
    Record(sim, &result);
    if (progress) progress(state.replans, sim.payload_W());
  }
  result.reached_goal = Distance(Position(sim.payload_W()), goal) <= scenario.loop.goal_tolerance_m;
  result.sim_time_s = sim.time_s();
  result.mapping_time_s = executor.mapping_time_s();
  result.robots_trace_W = executor.trace();
  return result;
}

}  // namespace haul::sim
