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
  const std::vector<double> v = node.AsNumbers(3);
  return {v[0], v[1], v[2]};
}

std::array<double, 3> ReadSigmas(const YamlNode& parent, const char* key,
                                 const std::array<double, 3>& fallback) {
  const auto child = parent.OptionalChild(key);
  if (!child) return fallback;
  child->AsNumbers(3);  // shape first: "expected a list of 3 numbers"
  const std::vector<YamlNode> elements = child->Elements();
  return {elements[0].AsPositiveNumber(), elements[1].AsPositiveNumber(),
          elements[2].AsPositiveNumber()};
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
    obstacles.push_back({{o.Number("x"), o.Number("y")}, o.NonNegativeNumberOr("radius", 0.0)});
  }
  return obstacles;
}

planner::RobotSpec ReadRobotDefaults(const YamlNode& root) {
  planner::RobotSpec spec;
  const auto robot = root.OptionalChild("robot");
  if (!robot) return spec;
  robot->ExpectKeys({"wheel_radius_m", "wheel_separation_m", "max_wheel_speed_radps"});
  spec.wheel_radius_m = robot->PositiveNumberOr("wheel_radius_m", spec.wheel_radius_m);
  spec.wheel_separation_m = robot->PositiveNumberOr("wheel_separation_m", spec.wheel_separation_m);
  spec.max_wheel_speed_radps =
      robot->PositiveNumberOr("max_wheel_speed_radps", spec.max_wheel_speed_radps);
  return spec;
}

std::vector<planner::RobotSpec> ReadFormation(const YamlNode& root) {
  const planner::RobotSpec defaults = ReadRobotDefaults(root);
  const YamlNode list = root.Child("formation");
  std::vector<planner::RobotSpec> robots;
  for (const YamlNode& r : list.Elements()) {
    r.ExpectKeys({"x", "y"});
    planner::RobotSpec spec = defaults;
    spec.offset_P = {r.Number("x"), r.Number("y")};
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
  s->function_tolerance = node->PositiveNumberOr("function_tolerance", s->function_tolerance);
  s->gradient_tolerance = node->PositiveNumberOr("gradient_tolerance", s->gradient_tolerance);
  s->parameter_tolerance = node->PositiveNumberOr("parameter_tolerance", s->parameter_tolerance);
  s->time_budget_s = node->PositiveNumberOr("time_budget_s", s->time_budget_s);
  s->num_threads = ReadPositiveInt(*node, "threads", s->num_threads);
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
  n->obstacle = node->PositiveNumberOr("obstacle", n->obstacle);
  n->speed_limit = node->PositiveNumberOr("speed_limit", n->speed_limit);
}

void ReadSim(const YamlNode& root, TeamSimOptions* s) {
  if (const auto d = root.OptionalChild("disturbance")) {
    d->ExpectKeys({"time_s", "dx", "dy"});
    s->disturbance = Disturbance{d->Child("time_s").AsNonNegativeNumber(),
                                 {d->NumberOr("dx", 0.0), d->NumberOr("dy", 0.0)}};
  }
  const auto node = root.OptionalChild("sim");
  if (!node) return;
  node->ExpectKeys({"dt_s", "motor_time_constant_s", "wheel_speed_noise_radps", "seed"});
  s->dt_s = node->PositiveNumberOr("dt_s", s->dt_s);
  s->motor_time_constant_s =
      node->NonNegativeNumberOr("motor_time_constant_s", s->motor_time_constant_s);
  s->wheel_speed_noise_radps =
      node->NonNegativeNumberOr("wheel_speed_noise_radps", s->wheel_speed_noise_radps);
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
  l->tick_s = node->PositiveNumberOr("tick_s", l->tick_s);
  l->goal_tolerance_m = node->PositiveNumberOr("goal_tolerance_m", l->goal_tolerance_m);
  l->max_extra_steps = static_cast<int>(node->IntegerOr("max_extra_steps", l->max_extra_steps));
  if (l->max_extra_steps < 0) {
    node->Child("max_extra_steps")
        .Fail("expected an integer >= 0, got " + std::to_string(l->max_extra_steps));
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
  p.time_step_s = root.PositiveNumberOr("time_step_s", p.time_step_s);
  p.safety_margin_m = root.NonNegativeNumberOr("safety_margin_m", p.safety_margin_m);
  s->system_radius_m = root.PositiveNumberOr("system_radius_m", s->system_radius_m);
  s->robot_radius_m = root.NonNegativeNumberOr("robot_radius_m", s->robot_radius_m);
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
  root.Child("steps");  // throws "missing required key" when absent
  s.task.steps = ReadPositiveInt(root, "steps", 0);
  s.task.obstacles = ReadObstacles(root);
  s.robots = ReadFormation(root);
  ReadPlanner(root, &s);
  ReadSim(root, &s.sim);
  ReadLoop(root, &s.loop);
  return s;
}

}  // namespace

std::string_view LoopModeName(LoopMode mode) { return planner::NameOf(kLoopModes, mode); }

LoopMode LoopModeFromName(std::string_view name) {
  return planner::ValueOf(kLoopModes, name, "loop mode");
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
