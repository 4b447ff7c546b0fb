#include "haul/sim/scenario.h"

#include <algorithm>
#include <stdexcept>

#include "haul/common/checks.h"
#include "haul/common/names.h"
#include "haul/common/schema.h"
#include "haul/common/team_config.h"  // OffsetSchema
#include "haul/common/yaml_config.h"

namespace haul::sim {
namespace {

constexpr NamedValue<LoopMode> kLoopModes[] = {{LoopMode::kStep, "step"},
                                                        {LoopMode::kContinuous, "continuous"}};

// The file as written, before the scenario derives from it (the robots from robot + formation,
// the bubble, the team's speed limits).
struct ScenarioFile {
  Scenario s;
  planner::RobotSpec robot;     // robot: the defaults every formation entry takes
  std::vector<Vec2> formation;  // formation: offsets in the payload frame
};

Pose2 ReadPose(const YamlNode& node) {
  const std::vector<double> v =
      node.AsBoundedNumbers({bounds::kPositionM, bounds::kPositionM, bounds::kAngleRad});
  return {v[0], v[1], v[2]};
}

std::array<double, 3> ReadSigmas(const YamlNode& node) {
  const std::vector<double> v =
      node.AsBoundedNumbers({bounds::kSigma, bounds::kSigma, bounds::kSigma});
  return {v[0], v[1], v[2]};
}

Schema<planner::Obstacle> ObstacleSchema() {
  using O = planner::Obstacle;
  Schema<O> s;
  s.Number("x_m", [](O& o) -> double& { return o.center_W.x_m; }, bounds::kPositionM,
           "centre, world frame", Need::kRequired)
      .Number("y_m", [](O& o) -> double& { return o.center_W.y_m; }, bounds::kPositionM,
              "centre, world frame", Need::kRequired)
      .Number("radius_m", &O::radius_m, bounds::kRadiusM, "0: a point obstacle");
  return s;
}

Schema<planner::RobotSpec> RobotDefaultsSchema() {
  using R = planner::RobotSpec;
  Schema<R> s;
  s.Number("wheel_radius_m", &R::wheel_radius_m, bounds::kWheelRadiusM, "wheel radius")
      .Number("wheel_separation_m", &R::wheel_separation_m, bounds::kWheelSeparationM,
              "distance between the wheel contact points")
      .Number("max_wheel_speed_radps", &R::max_wheel_speed_radps, bounds::kWheelSpeedRadps,
              "wheel speed limit");
  return s;
}

constexpr Bound kIterations{1, 1000000, "iterations"};

void ReadLinearSolver(const YamlNode& n, planner::SolverOptions* s) {
  try {
    s->linear_solver = planner::LinearSolverFromName(n.AsString());
  } catch (const std::invalid_argument& e) {
    n.Fail(e.what());
  }
}

Schema<planner::SolverOptions> SolverSchema() {
  using S = planner::SolverOptions;
  Schema<S> s;
  s.Integer("max_iterations", &S::max_iterations, kIterations, "Levenberg-Marquardt iterations")
      .Number("function_tolerance", &S::function_tolerance, bounds::kSolverTolerance,
              "Ceres function tolerance")
      .Number("gradient_tolerance", &S::gradient_tolerance, bounds::kSolverTolerance,
              "Ceres gradient tolerance")
      .Number("parameter_tolerance", &S::parameter_tolerance, bounds::kSolverTolerance,
              "Ceres parameter tolerance")
      .Custom("linear_solver", ReadLinearSolver, "one of", "sparse_normal_cholesky, sparse_normal_cholesky_eigen, dense_normal_cholesky, dense_qr",
              std::string(planner::LinearSolverName(S{}.linear_solver)),
              "the linear solver of each iteration")
      .Number("time_budget_s", &S::time_budget_s, bounds::kSolverBudgetS,
              "wall-time limit of one solve")
      .Integer("threads", &S::num_threads, bounds::kThreads, "Ceres threads");
  return s;
}

Schema<planner::NoiseSigmas> NoiseSchema() {
  using N = planner::NoiseSigmas;
  auto sigmas = [](std::array<double, 3> N::*m) {
    return [m](const YamlNode& n, N* t) { t->*m = ReadSigmas(n); };
  };
  const std::string range = "3 sigmas, " + DescribeBound(bounds::kSigma);
  Schema<N> s;
  s.Custom("state", sigmas(&N::state), "list", range, "", "pose prior: x, y (m), yaw (rad)")
      .Custom("terminal", sigmas(&N::terminal), "list", range, "", "prior on C_N toward the goal")
      .Custom("control", sigmas(&N::control), "list", range, "", "speed prior: vx, vy, w")
      .Custom("motion", sigmas(&N::motion), "list", range, "", "motion model: x, y, yaw")
      .Number("obstacle", &N::obstacle, bounds::kSigma, "obstacle factor")
      .Number("speed_limit", &N::speed_limit, bounds::kSigma, "speed-limit factor");
  return s;
}


Schema<TeamSimOptions> SimSchema() {
  using T = TeamSimOptions;
  Schema<T> s;
  s.Number("dt_s", &T::dt_s, bounds::kSimDtS, "integration sub-step")
      .Number("motor_time_constant_s", &T::motor_time_constant_s, bounds::kShortTimeS,
              "first-order wheel lag; 0: ideal motors")
      .Number("wheel_speed_noise_radps", &T::wheel_speed_noise_radps, bounds::kNoiseRadps,
              "additive wheel-speed noise std per wheel and sub-step")
      .Integer("seed", &T::seed, haul::bounds::kSeed, "RNG seed");
  return s;
}

Schema<Disturbance> DisturbanceSchema() {
  Schema<Disturbance> s;
  s.Number("time_s", &Disturbance::time_s, bounds::kEventTimeS, "simulated time of the push",
           Need::kRequired)
      .Number("dx_m", [](Disturbance& d) -> double& { return d.shift_W.x_m; }, bounds::kOffsetM,
              "world-frame shift of the payload and robots")
      .Number("dy_m", [](Disturbance& d) -> double& { return d.shift_W.y_m; }, bounds::kOffsetM,
              "world-frame shift");
  return s;
}

Schema<LoopOptions> LoopSchema() {
  using L = LoopOptions;
  Schema<L> s;
  s.Enum("mode", &L::mode, kLoopModes,
           "step (the paper's loop) or continuous (re-plan every tick_s)")
      .Number("tick_s", &L::tick_s, bounds::kLoopTickS, "continuous mode: re-plan period")
      .Number("goal_tolerance_m", &L::goal_tolerance_m, bounds::kToleranceM,
              "the mission stops once the centroid is this close")
      .Integer("max_extra_steps", &L::max_extra_steps, bounds::kExtraSteps,
               "one-step re-plans to the goal allowed after the last step");
  return s;
}

void ReadPreset(const YamlNode& n, ScenarioFile* f) {
  try {
    f->s.preset = planner::PresetFromName(n.AsString());
  } catch (const std::invalid_argument& e) {
    n.Fail(e.what());
  }
  f->s.planner.problem.noise = planner::PresetNoise(f->s.preset);
  f->s.planner.solver = planner::PresetSolverOptions(f->s.preset);
}

constexpr Bound kPenaltyRounds{0, 20, "rounds"};

void TaskFields(Schema<ScenarioFile>* s) {
  using F = ScenarioFile;
  s->Text("name", [](F& f) -> std::string& { return f.s.name; }, "label in the report (default: the file path)")
      .Custom("start", [](const YamlNode& n, F* f) { f->s.task.start_W = ReadPose(n); }, "pose",
              "[x_m, y_m, yaw_rad]", "", "start pose of the payload centroid (world frame)", Need::kRequired)
      .Custom("goal", [](const YamlNode& n, F* f) { f->s.task.goal_W = ReadPose(n); }, "pose",
              "[x_m, y_m, yaw_rad]", "", "goal pose; the reference heading turns from the start's to the goal's",
              Need::kRequired)
      .Integer("steps", [](F& f) -> int& { return f.s.task.steps; }, bounds::kSteps,
               "horizon length N (waypoints 0..N)", Need::kRequired)
      .Custom("preset", ReadPreset, "one of", "paper-table, reference-code", "",
              "the noise and solver preset (Presets, below); noise and solver override it",
              Need::kRequired)
      .List("obstacles", [](F& f) -> std::vector<planner::Obstacle>& { return f.s.task.obstacles; },
            ObstacleSchema(), "circular obstacles")
      .Section("robot", &F::robot, RobotDefaultsSchema(),
               "every robot's wheels (default: TurtleBot3 Waffle Pi)")
      .List("formation", &F::formation, OffsetSchema(),
            "robot offsets in the payload frame, at least one robot", Need::kRequired)
      .Nested<Disturbance>("disturbance", DisturbanceSchema(),
                           [](Disturbance d, F* f) { f->s.sim.disturbance = d; },
                           "a one-off push of payload and robots by (dx_m, dy_m) at simulated time "
                           "time_s");
}

void PlannerFields(Schema<ScenarioFile>* s) {
  using F = ScenarioFile;
  s->Number("time_step_s", [](F& f) -> double& { return f.s.planner.problem.time_step_s; },
            bounds::kStepTimeS, "Ts of the motion model and of each executed step")
      .Number("system_radius_m", [](F& f) -> double& { return f.s.system_radius_m; },
              bounds::kSystemRadiusM,
              "radius of the payload disc; the safety bubble is the larger of this and the "
              "outermost robot (offset + robot_radius_m)")
      .Number("robot_radius_m", [](F& f) -> double& { return f.s.robot_radius_m; },
              bounds::kRadiusM, "footprint radius of a robot")
      .Number("safety_margin_m", [](F& f) -> double& { return f.s.planner.problem.safety_margin_m; },
              bounds::kMarginM, "added to the bubble and to each obstacle's radius")
      .Section("solver", [](F& f) -> planner::SolverOptions& { return f.s.planner.solver; },
               SolverSchema(), "overrides of the preset's Ceres settings", Need::kOptional,
               "the preset's")
      .Section("noise", [](F& f) -> planner::NoiseSigmas& { return f.s.planner.problem.noise; },
               NoiseSchema(), "overrides of the preset's sigmas (standard deviations)",
               Need::kOptional, "the preset's")
      .Section("sim", [](F& f) -> TeamSimOptions& { return f.s.sim; }, SimSchema(),
               "the kinematic simulation")
      .Section("loop", [](F& f) -> LoopOptions& { return f.s.loop; }, LoopSchema(),
               "the mission loop")
      .Bool("prior_to_previous_solution",
            [](F& f) -> bool& { return f.s.planner.prior_to_previous_solution; },
            "true reproduces the authors' code, whose state prior pulls toward the previous "
            "solution (false: toward the reference)")
      .Bool("route_around_obstacles",
            [](F& f) -> bool& { return f.s.planner.problem.route_around_obstacles; },
            "when obstacles block the straight start-goal line, the priors' reference goes "
            "around them (grid A*, shortened, resampled by arc length); false is the paper's "
            "straight reference, which can only weave")
      .Bool("footprints", [](F& f) -> bool& { return f.s.footprints; },
            "true: fg also keeps each robot's disc (robot_radius_m) off the obstacles and may "
            "turn the team to fit; the bubble is then the payload's disc (system_radius_m), and "
            "clearance is judged on it and on every robot's disc. The MPC baselines keep the "
            "bubble. false: the paper's bubble only")
      .Integer("max_penalty_rounds",
               [](F& f) -> int& { return f.s.planner.problem.max_penalty_rounds; },
               kPenaltyRounds,
               "re-solves with ten-fold stiffer obstacle terms while a solution cuts more than "
               "1 mm into a safety radius; 0 keeps the paper's purely soft obstacle terms");
}

// Fields are read in table order: preset (TaskFields) sets the noise and solver defaults before
// PlannerFields' noise and solver sections override them.
Schema<ScenarioFile> ScenarioSchema() {
  Schema<ScenarioFile> s;
  TaskFields(&s);
  PlannerFields(&s);
  return s;
}

// A mission the offline run cannot finish in useful time is refused before it starts, at the
// key that makes it so.
void CheckCost(const YamlNode& root, const Scenario& s) {
  const std::string error = MissionCostError(s);
  if (error.empty()) return;
  const bool replans = error.find("loop.tick_s") != std::string::npos;
  const char* section = replans ? "loop" : "sim";
  const char* key = replans ? "tick_s" : "dt_s";
  const YamlNode at = root.Has(section) && root.Child(section).Has(key)
                          ? root.Child(section).Child(key)
                          : root.Child("steps");
  at.Fail(error);
}

// What the scenario derives from the file.
Scenario Finish(const YamlNode& root, ScenarioFile f) {
  Scenario& s = f.s;
  if (s.name.empty()) s.name = root.source();
  if (f.formation.empty()) root.Child("formation").Fail("expected at least one robot, got an empty list");
  for (const Vec2& offset : f.formation) {
    s.robots.push_back(f.robot);
    s.robots.back().offset_P = offset;
  }
  planner::ProblemOptions& p = s.planner.problem;
  p.system_radius_m = BubbleRadius(s.system_radius_m, s.robot_radius_m, s.robots);
  if (s.footprints) {
    p.system_radius_m = s.system_radius_m;
    p.robot_radius_m = s.robot_radius_m;
    for (const planner::RobotSpec& r : s.robots) p.robot_offsets_P.push_back(r.offset_P);
  }
  p.max_speed_mps = planner::TeamMaxSpeed(s.robots);
  p.max_yaw_rate_radps = planner::TeamMaxYawRate(s.robots);
  std::string error;
  if (!s.planner.IsValid(&error)) root.Fail(error);
  CheckCost(root, s);
  return s;
}

Scenario Parse(const YamlNode& root) {
  ScenarioFile f;
  ScenarioSchema().ReadInto(root, &f);
  return Finish(root, std::move(f));
}

}  // namespace

std::string_view LoopModeName(LoopMode mode) { return NameOf(kLoopModes, mode); }

LoopMode LoopModeFromName(std::string_view name) {
  return ValueOf(kLoopModes, name, "loop mode");
}

std::string MissionCostError(const Scenario& s) {
  const double mission_s = s.task.steps * s.planner.problem.time_step_s;
  const double replans = s.loop.mode == LoopMode::kContinuous
                             ? mission_s / s.loop.tick_s + s.loop.max_extra_steps
                             : s.task.steps + s.loop.max_extra_steps;
  if (!InBound(replans, bounds::kReplans)) {
    return "the mission would take steps * time_step_s / loop.tick_s = " + ShortNumber(replans) +
           " replans; expected " + DescribeBound(bounds::kReplans);
  }
  const double sim_steps = mission_s / s.sim.dt_s;
  if (!InBound(sim_steps, bounds::kSimSteps)) {
    return "the mission would take steps * time_step_s / sim.dt_s = " + ShortNumber(sim_steps) +
           " simulation steps; expected " + DescribeBound(bounds::kSimSteps);
  }
  return "";
}

double BubbleRadius(double system_radius_m, double robot_radius_m,
                    const std::vector<planner::RobotSpec>& robots) {
  double radius = system_radius_m;
  for (const planner::RobotSpec& r : robots) {
    radius = std::max(radius, Norm(r.offset_P) + robot_radius_m);
  }
  return radius;
}

Scenario LoadScenario(const std::string& file_path) { return Parse(YamlNode::LoadFile(file_path)); }

std::vector<FieldDoc> ScenarioFields() { return ScenarioSchema().Document(); }

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name) {
  return Parse(YamlNode::LoadString(yaml_text, source_name));
}

}  // namespace haul::sim
