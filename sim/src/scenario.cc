#include "haul/sim/scenario.h"

#include <algorithm>
#include <stdexcept>

#include "haul/common/yaml_config.h"
#include "haul/planner/checks.h"

namespace haul::sim {
namespace {

constexpr planner::NamedValue<LoopMode> kLoopModes[] = {{LoopMode::kStep, "step"},
                                                        {LoopMode::kContinuous, "continuous"}};

Pose2 ReadPose(const YamlNode& node) {
  const std::vector<double> v =
      node.AsBoundedNumbers({bounds::kPositionM, bounds::kPositionM, bounds::kAngleRad});
  return {v[0], v[1], v[2]};
}

std::array<double, 3> ReadSigmas(const YamlNode& parent, const char* key,
                                 const std::array<double, 3>& fallback) {
  const auto child = parent.OptionalChild(key);
  if (!child) return fallback;
  const std::vector<double> v =
      child->AsBoundedNumbers({bounds::kSigma, bounds::kSigma, bounds::kSigma});
  return {v[0], v[1], v[2]};
}

int ReadPositiveInt(const YamlNode& parent, const char* key, int fallback) {
  const auto child = parent.OptionalChild(key);
  if (!child) return fallback;
  const int64_t value = child->AsInteger();
  if (value < 1 || value > 1000000) {
    child->Fail("expected an integer in [1, 1000000], got " + child->Describe());
  }
  return static_cast<int>(value);
}

std::vector<planner::Obstacle> ReadObstacles(const YamlNode& root) {
  std::vector<planner::Obstacle> obstacles;
  const auto list = root.OptionalChild("obstacles");
  if (!list || list->IsNull()) return obstacles;
  for (const YamlNode& o : list->Elements()) {
    o.ExpectKeys({"x", "y", "radius"});
    obstacles.push_back({{o.Bounded("x", bounds::kPositionM), o.Bounded("y", bounds::kPositionM)},
                         o.BoundedOr("radius", bounds::kRadiusM, 0.0)});
  }
  return obstacles;
}

planner::RobotSpec ReadRobotDefaults(const YamlNode& root) {
  planner::RobotSpec spec;
  const auto robot = root.OptionalChild("robot");
  if (!robot) return spec;
  robot->ExpectKeys({"wheel_radius_m", "wheel_separation_m", "max_wheel_speed_radps"});
  spec.wheel_radius_m =
      robot->BoundedOr("wheel_radius_m", bounds::kWheelRadiusM, spec.wheel_radius_m);
  spec.wheel_separation_m =
      robot->BoundedOr("wheel_separation_m", bounds::kWheelSeparationM, spec.wheel_separation_m);
  spec.max_wheel_speed_radps = robot->BoundedOr("max_wheel_speed_radps", bounds::kWheelSpeedRadps,
                                                spec.max_wheel_speed_radps);
  return spec;
}

std::vector<planner::RobotSpec> ReadFormation(const YamlNode& root) {
  const planner::RobotSpec defaults = ReadRobotDefaults(root);
  const YamlNode list = root.Child("formation");
  std::vector<planner::RobotSpec> robots;
  for (const YamlNode& r : list.Elements()) {
    r.ExpectKeys({"x", "y"});
    planner::RobotSpec spec = defaults;
    spec.offset_P = {r.Bounded("x", bounds::kOffsetM), r.Bounded("y", bounds::kOffsetM)};
    robots.push_back(spec);
  }
  if (robots.empty()) list.Fail("expected at least one robot, got an empty list");
  return robots;
}

void ReadSolver(const YamlNode& root, planner::SolverOptions* s) {
  const auto node = root.OptionalChild("solver");
  if (!node) return;
  node->ExpectKeys({"max_iterations", "function_tolerance", "gradient_tolerance",
                    "parameter_tolerance", "linear_solver", "time_budget_s", "threads"});
  s->max_iterations = ReadPositiveInt(*node, "max_iterations", s->max_iterations);
  s->function_tolerance =
      node->BoundedOr("function_tolerance", bounds::kSolverTolerance, s->function_tolerance);
  s->gradient_tolerance =
      node->BoundedOr("gradient_tolerance", bounds::kSolverTolerance, s->gradient_tolerance);
  s->parameter_tolerance =
      node->BoundedOr("parameter_tolerance", bounds::kSolverTolerance, s->parameter_tolerance);
  s->time_budget_s = node->BoundedOr("time_budget_s", bounds::kSolverBudgetS, s->time_budget_s);
  if (node->Has("threads")) {
    s->num_threads = static_cast<int>(node->Child("threads").AsBoundedInteger(bounds::kThreads));
  }
  if (const auto solver = node->OptionalChild("linear_solver")) {
    try {
      s->linear_solver = planner::LinearSolverFromName(solver->AsString());
    } catch (const std::invalid_argument& e) {
      solver->Fail(e.what());
    }
  }
}

void ReadNoise(const YamlNode& root, planner::NoiseSigmas* n) {
  const auto node = root.OptionalChild("noise");
  if (!node) return;
  node->ExpectKeys({"state", "terminal", "control", "motion", "obstacle", "speed_limit"});
  n->state = ReadSigmas(*node, "state", n->state);
  n->terminal = ReadSigmas(*node, "terminal", n->terminal);
  n->control = ReadSigmas(*node, "control", n->control);
  n->motion = ReadSigmas(*node, "motion", n->motion);
  n->obstacle = node->BoundedOr("obstacle", bounds::kSigma, n->obstacle);
  n->speed_limit = node->BoundedOr("speed_limit", bounds::kSigma, n->speed_limit);
}

void ReadSim(const YamlNode& root, TeamSimOptions* s) {
  if (const auto d = root.OptionalChild("disturbance")) {
    d->ExpectKeys({"time_s", "dx", "dy"});
    s->disturbance = Disturbance{
        d->Bounded("time_s", bounds::kEventTimeS),
        {d->BoundedOr("dx", bounds::kOffsetM, 0.0), d->BoundedOr("dy", bounds::kOffsetM, 0.0)}};
  }
  const auto node = root.OptionalChild("sim");
  if (!node) return;
  node->ExpectKeys({"dt_s", "motor_time_constant_s", "wheel_speed_noise_radps", "seed"});
  s->dt_s = node->BoundedOr("dt_s", bounds::kSimDtS, s->dt_s);
  s->motor_time_constant_s =
      node->BoundedOr("motor_time_constant_s", bounds::kShortTimeS, s->motor_time_constant_s);
  s->wheel_speed_noise_radps =
      node->BoundedOr("wheel_speed_noise_radps", bounds::kNoiseRadps, s->wheel_speed_noise_radps);
  const int64_t seed = node->IntegerOr("seed", static_cast<int64_t>(s->seed));
  if (seed < 0) node->Child("seed").Fail("expected an integer >= 0, got " + std::to_string(seed));
  s->seed = static_cast<uint64_t>(seed);
}

void ReadLoop(const YamlNode& root, LoopOptions* l) {
  const auto node = root.OptionalChild("loop");
  if (!node) return;
  node->ExpectKeys({"mode", "tick_s", "goal_tolerance_m", "max_extra_steps"});
  if (const auto mode = node->OptionalChild("mode")) {
    try {
      l->mode = LoopModeFromName(mode->AsString());
    } catch (const std::invalid_argument& e) {
      mode->Fail(e.what());
    }
  }
  l->tick_s = node->BoundedOr("tick_s", bounds::kLoopTickS, l->tick_s);
  l->goal_tolerance_m =
      node->BoundedOr("goal_tolerance_m", bounds::kToleranceM, l->goal_tolerance_m);
  if (node->Has("max_extra_steps")) {
    l->max_extra_steps =
        static_cast<int>(node->Child("max_extra_steps").AsBoundedInteger(bounds::kExtraSteps));
  }
}

planner::Preset ReadPreset(const YamlNode& root) {
  const YamlNode node = root.Child("preset");
  try {
    return planner::PresetFromName(node.AsString());
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
}

void ReadPlanner(const YamlNode& root, Scenario* s) {
  s->preset = ReadPreset(root);
  planner::ProblemOptions& p = s->planner.problem;
  p.noise = planner::PresetNoise(s->preset);
  s->planner.solver = planner::PresetSolverOptions(s->preset);
  ReadNoise(root, &p.noise);
  ReadSolver(root, &s->planner.solver);
  p.time_step_s = root.BoundedOr("time_step_s", bounds::kStepTimeS, p.time_step_s);
  p.safety_margin_m = root.BoundedOr("safety_margin_m", bounds::kMarginM, p.safety_margin_m);
  s->system_radius_m =
      root.BoundedOr("system_radius_m", bounds::kSystemRadiusM, s->system_radius_m);
  s->robot_radius_m = root.BoundedOr("robot_radius_m", bounds::kRadiusM, s->robot_radius_m);
  p.system_radius_m = BubbleRadius(s->system_radius_m, s->robot_radius_m, s->robots);
  p.max_speed_mps = planner::TeamMaxSpeed(s->robots);
  p.max_yaw_rate_radps = planner::TeamMaxYawRate(s->robots);
  s->planner.prior_to_previous_solution = root.BoolOr("prior_to_previous_solution", false);
  p.route_around_obstacles = root.BoolOr("route_around_obstacles", p.route_around_obstacles);
  if (const auto rounds = root.OptionalChild("max_penalty_rounds")) {
    const int64_t value = rounds->AsInteger();
    if (value < 0 || value > 20)
      rounds->Fail("expected an integer in [0, 20], got " + rounds->Describe());
    p.max_penalty_rounds = static_cast<int>(value);
  }
  std::string error;
  if (!s->planner.IsValid(&error)) root.Fail(error);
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

Scenario Parse(const YamlNode& root) {
  root.ExpectKeys({"name",
                   "start",
                   "goal",
                   "steps",
                   "preset",
                   "obstacles",
                   "formation",
                   "disturbance",
                   "time_step_s",
                   "system_radius_m",
                   "robot_radius_m",
                   "safety_margin_m",
                   "robot",
                   "solver",
                   "noise",
                   "sim",
                   "loop",
                   "prior_to_previous_solution",
                   "route_around_obstacles",
                   "max_penalty_rounds"});
  Scenario s;
  s.name = root.StringOr("name", root.source());
  s.task.start_W = ReadPose(root.Child("start"));
  s.task.goal_W = ReadPose(root.Child("goal"));
  s.task.steps = static_cast<int>(root.Child("steps").AsBoundedInteger(bounds::kSteps));
  s.task.obstacles = ReadObstacles(root);
  s.robots = ReadFormation(root);
  ReadPlanner(root, &s);
  ReadSim(root, &s.sim);
  ReadLoop(root, &s.loop);
  CheckCost(root, s);
  return s;
}

}  // namespace

std::string_view LoopModeName(LoopMode mode) { return planner::NameOf(kLoopModes, mode); }

LoopMode LoopModeFromName(std::string_view name) {
  return planner::ValueOf(kLoopModes, name, "loop mode");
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

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name) {
  return Parse(YamlNode::LoadString(yaml_text, source_name));
}

}  // namespace haul::sim
