#include "haul/planner/online.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "haul/common/checks.h"
#include "haul/common/names.h"
#include "haul/planner/methods.h"
#include "online_internal.h"

namespace haul::planner {
namespace {

using internal::Fixed;
using internal::Measurement;

constexpr double kNsPerS = 1e9;
// Headroom left on the wheels for the heading and along-track corrections.
constexpr double kPlanSpeedFraction = 0.9;
constexpr double kMaxAlongTrackErrorM = 0.1;

double Seconds(int64_t ns) { return static_cast<double>(ns) / kNsPerS; }
int64_t Nanoseconds(double s) { return static_cast<int64_t>(std::llround(s * kNsPerS)); }

msg::PlanTermination TerminationOf(const SolveSummary& s, double budget_s) {
  if (s.termination == "CONVERGENCE") return msg::PlanTermination::kConverged;
  if (s.termination == "NO_CONVERGENCE") {
    return s.solve_time_s >= budget_s ? msg::PlanTermination::kTimeBudget
                                      : msg::PlanTermination::kMaxIterations;
  }
  return msg::PlanTermination::kFailed;
}

// Execution phases inside kRunning: pivot to the tangents, arcs; pivot to the travel
// direction, drive.
enum class Phase { kRotateAlign, kRotate, kAlign, kDrive };

}  // namespace

constexpr NamedValue<OnlineState> kStateNames[] = {
    {OnlineState::kWaitForTeam, "wait_for_team"}, {OnlineState::kCheckFormation, "check_formation"},
    {OnlineState::kRunning, "running"},           {OnlineState::kHold, "hold"},
    {OnlineState::kRecover, "recover"},           {OnlineState::kGoal, "goal"},
    {OnlineState::kStopped, "stopped"},
};

// The names are string literals, so the view's data is NUL-terminated.
const char* ToString(OnlineState state) { return NameOf(kStateNames, state).data(); }

bool ExecutionOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    *error = "ExecutionOptions: " + what;
    return false;
  };
  if (!(rotation_threshold_rad > 0.0 && rotation_threshold_rad < kPi)) {
    return fail("rotation_threshold_rad must be in (0, pi), got " +
                std::to_string(rotation_threshold_rad));
  }
  if (!(realign_factor >= 1.0)) {
    return fail("realign_factor must be >= 1, got " + std::to_string(realign_factor));
  }
  if (!(min_speed_mps >= 0.0)) {
    return fail("min_speed_mps must be >= 0, got " + std::to_string(min_speed_mps));
  }
  if (!(pivot_speed_fraction > 0.0 && pivot_speed_fraction <= 1.0)) {
    return fail("pivot_speed_fraction must be in (0, 1], got " +
                std::to_string(pivot_speed_fraction));
  }
  if (max_failed_solves < 1) {
    return fail("max_failed_solves must be >= 1, got " + std::to_string(max_failed_solves));
  }
  return true;
}

std::vector<RobotSpec> RobotSpecsFromConfig(const TeamConfig& config) {
  std::vector<RobotSpec> specs;
  for (const RobotConfig& r : config.robots) {
    RobotSpec s;
    s.offset_P = r.formation_m.value_or(Vec2{});
    s.wheel_radius_m = r.wheel_radius_m;
    s.wheel_separation_m = r.wheel_separation_m;
    s.max_wheel_speed_radps = r.max_wheel_speed_radps;
    specs.push_back(s);
  }
  return specs;
}

FactorGraphOptions PlannerOptionsFromConfig(const TeamConfig& config,
                                            const std::vector<RobotSpec>& robots) {
  const PlannerSettings& p = config.planner;
  const Preset preset = PresetFromName(p.preset);
  FactorGraphOptions o;
  o.problem.time_step_s = p.step_time_s;
  o.problem.noise = PresetNoise(preset);
  o.problem.system_radius_m = p.system_radius_m;
  o.problem.safety_margin_m = p.safety_margin_m;
  double max_linear = TeamMaxSpeed(robots);
  for (const RobotConfig& r : config.robots) max_linear = std::min(max_linear, r.max_linear_mps);
  o.problem.max_speed_mps = kPlanSpeedFraction * max_linear;
  o.problem.max_yaw_rate_radps = kPlanSpeedFraction * TeamMaxYawRate(robots);
  o.solver = PresetSolverOptions(preset);
  o.solver.time_budget_s = std::min(o.solver.time_budget_s, 0.5 / p.control_rate_hz);
  return o;
}

struct OnlineController::Impl {
  struct Member {
    const RobotConfig* config = nullptr;
    RobotSpec spec;
    uint64_t sequence = 0;
  };

  TeamConfig config;
  ExecutionOptions execution;
  FactorGraphOptions planner_options;
  std::unique_ptr<Planner> planner;  // config.planner.method's (methods.h)
  std::vector<Member> team;
  std::vector<RobotMotion> motions;  // scratch, one per member
  std::vector<int> signs;            // scratch: +1 forward, -1 reverse driving
  OnlineState state = OnlineState::kWaitForTeam;
  Phase phase = Phase::kAlign;
  int64_t start_ns = -1;
  int64_t last_tick_ns = -1;
  int64_t end_at_ns = 0;  // kGoal, kStopped, kRecover: STOP until then
  double model_time_s = 0.0;
  double drive_fraction = 0.0;  // share of the last period the plan's clock ran
  bool has_prediction = false;
  Vec2 predicted_W;
  Vec2 last_velocity_W;
  int failed_solves = 0;
  int solves = 0;
  std::string reason;  // why the current state was entered
  std::optional<OnlineState> stamped_state;  // the state state_since_ns belongs to
  int64_t state_since_ns = 0;                // wall ns of the tick that entered it
  bool done = false;
  int exit_code = kExitFailure;
  std::string exit_message;
  std::vector<uint32_t> lost;  // ids lost, awaiting removal in kRecover
  int64_t wait_until_ns = -1;  // on_robot_loss wait: the lost robots must be back by then
  std::string lost_what;       // why they were lost, for the final message
  OnlineOutputs* out = nullptr;
  OnlineTime now;
  uint64_t frame_number = 0;
  msg::LatencyStamps latency;  // of that frame and this tick: every command carries them

  Impl(const TeamConfig& c, const ExecutionOptions& e);
  void Event(const std::string& text) { out->events.push_back(text); }
  void Enter(OnlineState next, const std::string& why);
  void End(OnlineState next, int code, const std::string& why);

  // One tick per state.
  void TickWait(const OnlineInputs& in);
  void TickCheckFormation(const OnlineInputs& in);
  void TickMission(const OnlineInputs& in);
  void TickStopping(const OnlineInputs& in);

  bool CheckRobots(const OnlineInputs& in);
  bool LostRobotsBack(const OnlineInputs& in);
  void OnRobotsLost(const std::vector<std::string>& problems);
  bool StartMission(const Measurement& m, bool check_formation);
  void PlanAndExecute(const Measurement& m);
  void Rotate(const Measurement& m, const Pose2& target_W);
  void Translate(const Measurement& m, const CentroidVelocity& u);
  void AdvanceModelClock();
  PlanRequest NextRequest(const Pose2& X_WP) const;

  void StopAll(double heading_rad);
  void Command(Member& member, msg::RobotMode mode, const Twist2& twist, double heading_rad);
  void DriveMotions();
  void Pivot(size_t i, double heading_W, double error_rad);
  std::vector<const RobotConfig*> Members() const;
  Task MissionTask(const Pose2& start_W) const;
};

OnlineController::Impl::Impl(const TeamConfig& c, const ExecutionOptions& e)
    : config(c), execution(e) {
  std::string error;
  if (!execution.IsValid(&error)) throw std::invalid_argument(error);
  const std::vector<RobotSpec> specs = RobotSpecsFromConfig(config);
  for (size_t i = 0; i < config.robots.size(); ++i) {
    team.push_back({&config.robots[i], specs[i], 0});
  }
  planner_options = PlannerOptionsFromConfig(config, specs);
  planner = MakePlanner(config.planner.method, planner_options);
}

// The configured mission (goal, steps, obstacles) from `start_W`.
Task OnlineController::Impl::MissionTask(const Pose2& start_W) const {
  Task task;
  task.start_W = start_W;
  task.goal_W = config.planner.goal;
  task.steps = config.planner.steps;
  for (const haul::Obstacle& o : config.obstacles) {
    task.obstacles.push_back({{o.x_m, o.y_m}, o.radius_m});
  }
  return task;
}

std::vector<const RobotConfig*> OnlineController::Impl::Members() const {
  std::vector<const RobotConfig*> members;
  for (const Member& m : team) members.push_back(m.config);
  return members;
}

// Logs state changes only: a reason that changes every tick (the age of a stalled frame) would
// flood the log; PlanStatus::detail carries the current one.
void OnlineController::Impl::Enter(OnlineState next, const std::string& why) {
  if (next != state) {
    Event(std::string(ToString(state)) + " -> " + ToString(next) + (why.empty() ? "" : ": ") + why);
  }
  state = next;
  reason = why;
}

void OnlineController::Impl::End(OnlineState next, int code, const std::string& why) {
  Enter(next, why);
  exit_code = code;
  exit_message = why;
  end_at_ns = now.mono_ns + Nanoseconds(config.planner.goal_hold_s);
  has_prediction = false;
  drive_fraction = 0.0;
}

void OnlineController::Impl::TickWait(const OnlineInputs& in) {
  const std::vector<std::string> bodies = internal::MissingBodies(
      config.payload_mocap_body, Members(), in.mocap, now.mono_ns, config.planner.mocap_timeout_s);
  std::vector<std::string> robots;
  for (const Member& m : team) {
    const std::string problem = internal::StartProblem(*m.config, in, now.mono_ns, config.planner);
    if (!problem.empty()) robots.push_back(problem);
  }
  StopAll(0.0);
  if (bodies.empty() && robots.empty()) {
    Enter(OnlineState::kCheckFormation, "every mocap body tracked and every agent ready");
    TickCheckFormation(in);
    return;
  }
  const double waited_s = Seconds(now.mono_ns - start_ns);
  if (waited_s < config.planner.start_timeout_s) return;
  std::string why = "team not ready after " + Fixed(waited_s, 1) + " s (start_timeout_s " +
                    Fixed(config.planner.start_timeout_s, 1) + ")";
  const std::string stale =
      internal::MocapStale(in.mocap, now.mono_ns, config.planner.mocap_timeout_s);
  if (!stale.empty()) {
    why += "; " + stale + " (is " + internal::PoseSourceHint(config) + " running?)";
  } else if (!bodies.empty()) {
    why += "; mocap bodies not tracked: " + internal::Join(bodies, ", ");
  }
  if (!robots.empty()) why += "; " + internal::Join(robots, "; ");
  End(OnlineState::kStopped, kExitFault, why);
}

void OnlineController::Impl::TickCheckFormation(const OnlineInputs& in) {
  const Measurement m = internal::Measure(config.payload_mocap_body, Members(), in.mocap);
  if (!m.ok) {
    Enter(OnlineState::kWaitForTeam, m.problem);
    return;
  }
  if (!StartMission(m, /*check_formation=*/true)) return;
  out->commands.clear();
  TickMission(in);  // the first plan and commands in the same tick
}

// Measures the formation (checked against the configuration at start), and plans from the
// measured pose with a fresh task. False when the formation disagrees with the configuration.
bool OnlineController::Impl::StartMission(const Measurement& m, bool check_formation) {
  for (size_t i = 0; i < team.size(); ++i) {
    const Vec2 measured = Position(Between(m.X_WP, m.X_WR[i]));
    const std::optional<Vec2>& configured = team[i].config->formation_m;
    if (check_formation && configured.has_value()) {
      const double distance = Distance(measured, *configured);
      if (distance > config.planner.formation_tolerance_m) {
        End(OnlineState::kStopped, kExitConfig,
            internal::FormationMismatch(*team[i].config, measured, distance,
                                        config.planner.formation_tolerance_m));
        return false;
      }
    }
    team[i].spec.offset_P = measured;
  }
  planner->Reset(MissionTask(m.X_WP));  // validated config: cannot throw for a finite measured start
  model_time_s = 0.0;
  phase = Phase::kAlign;
  has_prediction = false;
  failed_solves = 0;
  std::string formation;
  for (size_t i = 0; i < team.size(); ++i) {
    formation += (i ? ", " : "") + std::string("robot ") + std::to_string(team[i].config->id) +
                 " (" + Fixed(team[i].spec.offset_P.x_m, 3) + ", " +
                 Fixed(team[i].spec.offset_P.y_m, 3) + ")";
  }
  Enter(OnlineState::kRunning, "formation " + formation + "; planning from (" +
                                   Fixed(m.X_WP.x_m, 3) + ", " + Fixed(m.X_WP.y_m, 3) + ", " +
                                   Fixed(m.X_WP.yaw_rad, 3) + ")");
  return true;
}

// False (and the team being stopped) when a robot is lost.
bool OnlineController::Impl::CheckRobots(const OnlineInputs& in) {
  std::vector<std::string> problems;
  lost.clear();
  for (const Member& m : team) {
    const std::string problem = internal::RobotProblem(*m.config, in, now.mono_ns, config.planner);
    if (problem.empty()) continue;
    problems.push_back(problem);
    lost.push_back(m.config->id);
  }
  if (problems.empty()) return true;
  OnRobotsLost(problems);
  return false;
}

void OnlineController::Impl::OnRobotsLost(const std::vector<std::string>& problems) {
  const std::string what = "robot lost: " + internal::Join(problems, "; ");
  if (config.planner.on_robot_loss == RobotLossPolicy::kReplan && lost.size() < team.size()) {
    team.erase(std::remove_if(team.begin(), team.end(),
                              [this](const Member& m) {
                                return std::find(lost.begin(), lost.end(), m.config->id) !=
                                       lost.end();
                              }),
               team.end());
    End(OnlineState::kRecover, kExitFailure, what + "; re-planning with the remaining robots");
  } else if (config.planner.on_robot_loss == RobotLossPolicy::kWait) {
    End(OnlineState::kRecover, kExitFailure,
        what + "; team stopped, waiting up to " + Fixed(config.planner.start_timeout_s, 1) +
            " s (start_timeout_s) for it to come back");
    wait_until_ns = now.mono_ns + Nanoseconds(config.planner.start_timeout_s);
    lost_what = what;
  } else {
    End(OnlineState::kStopped, kExitFault, what);
  }
  StopAll(0.0);
}

void OnlineController::Impl::TickMission(const OnlineInputs& in) {
  AdvanceModelClock();
  if (!CheckRobots(in)) return;
  const Measurement m = internal::Measure(config.payload_mocap_body, Members(), in.mocap);
  const std::string stale =
      internal::MocapStale(in.mocap, now.mono_ns, config.planner.mocap_timeout_s);
  if (!stale.empty() || !m.ok) {
    Enter(OnlineState::kHold, stale.empty() ? m.problem : stale);
    has_prediction = false;
    StopAll(0.0);
    return;
  }
  if (state == OnlineState::kHold) {
    Enter(OnlineState::kRunning, "fresh mocap frame " + std::to_string(m.frame_number));
    phase = Phase::kAlign;
  }
  const double to_goal = Distance(Position(m.X_WP), Position(config.planner.goal));
  out->status.measured_pose = m.X_WP;
  out->status.distance_to_goal_m = to_goal;
  if (to_goal <= config.planner.goal_tolerance_m) {
    End(OnlineState::kGoal, kExitGoal,
        "goal reached: centroid " + Fixed(to_goal, 4) + " m from the goal (tolerance " +
            Fixed(config.planner.goal_tolerance_m, 4) + " m)");
    StopAll(m.X_WP.yaw_rad);
    return;
  }
  PlanAndExecute(m);
}

void OnlineController::Impl::AdvanceModelClock() {
  if (last_tick_ns >= 0) model_time_s += drive_fraction * Seconds(now.mono_ns - last_tick_ns);
  drive_fraction = 0.0;
}

// The continuous loop of sim::RunMission: the first interval shrinks to the next waypoint;
// after the last one, one step of a control period toward the goal.
PlanRequest OnlineController::Impl::NextRequest(const Pose2& X_WP) const {
  const double Ts = config.planner.step_time_s;
  const int step = static_cast<int>(std::floor(model_time_s / Ts + 1e-9));
  if (step >= config.planner.steps) return {X_WP, step, 1.0 / config.planner.control_rate_hz};
  return {X_WP, step, (step + 1) * Ts - model_time_s};
}

void OnlineController::Impl::PlanAndExecute(const Measurement& m) {
  const PlanRequest request = NextRequest(m.X_WP);
  const PlanResult plan = planner->Plan(request);
  ++solves;
  msg::PlanStatus& s = out->status;
  s.step = static_cast<uint32_t>(std::min(request.step, config.planner.steps));
  s.horizon_poses = plan.poses_W;
  s.solve_time_ms = plan.summary.solve_time_s * 1e3;
  s.iterations = static_cast<uint32_t>(plan.summary.iterations);
  s.final_cost = plan.summary.final_cost;
  s.termination = TerminationOf(plan.summary, planner_options.solver.time_budget_s);
  if (!plan.summary.usable || plan.controls_W.empty() || plan.poses_W.size() < 2) {
    StopAll(m.X_WP.yaw_rad);
    has_prediction = false;
    if (++failed_solves >= execution.max_failed_solves) {
      End(OnlineState::kStopped, kExitFault,
          "planner failed " + std::to_string(failed_solves) +
              " solves in a row (last: " + plan.summary.termination + ")");
    }
    return;
  }
  failed_solves = 0;
  // The payload turns to the plan's final heading at once, then translates: one pair of
  // pivots instead of one per waypoint (the yaw does not enter the obstacle terms).
  const double yaw_error = WrapAngle(plan.poses_W.back().yaw_rad - m.X_WP.yaw_rad);
  const bool rotating = phase == Phase::kRotateAlign || phase == Phase::kRotate;
  const double threshold = execution.rotation_threshold_rad * (rotating ? 0.5 : 1.0);
  if (std::abs(yaw_error) > threshold) {
    if (!rotating) phase = Phase::kRotateAlign;
    Rotate(m, plan.poses_W.back());
  } else {
    if (rotating) phase = Phase::kAlign;
    Translate(m, plan.controls_W.front());
  }
}

void OnlineController::Impl::Rotate(const Measurement& m, const Pose2& target_W) {
  has_prediction = false;
  const double error = WrapAngle(target_W.yaw_rad - m.X_WP.yaw_rad);
  std::vector<RobotSpec> specs;
  for (const Member& member : team) specs.push_back(member.spec);
  const double limit = 0.5 * TeamMaxYawRate(specs);
  const double rate = std::clamp(config.planner.heading_gain * error, -limit, limit);
  MapRotation(m.X_WP.yaw_rad, rate, specs, &motions);
  bool aligned = true;
  for (size_t i = 0; i < team.size(); ++i) {
    const double e = WrapAngle(motions[i].heading_W_rad - m.X_WR[i].yaw_rad);
    const double tolerance = config.planner.heading_tolerance_rad *
                             (phase == Phase::kRotate ? execution.realign_factor : 1.0);
    if (std::abs(e) > tolerance) aligned = false;
    motions[i].twist.angular_radps += config.planner.heading_gain * e;
  }
  phase = aligned ? Phase::kRotate : Phase::kRotateAlign;
  if (phase == Phase::kRotate) {
    DriveMotions();
    return;
  }
  for (size_t i = 0; i < team.size(); ++i) {
    Pivot(i, motions[i].heading_W_rad, WrapAngle(motions[i].heading_W_rad - m.X_WR[i].yaw_rad));
  }
}

void OnlineController::Impl::Translate(const Measurement& m, const CentroidVelocity& u) {
  const Vec2 velocity{u.vx_mps, u.vy_mps};
  double speed = Norm(velocity);
  if (speed < execution.min_speed_mps) {
    has_prediction = false;
    StopAll(m.X_WP.yaw_rad);
    return;
  }
  const double direction = std::atan2(velocity.y_m, velocity.x_m);
  const Vec2 unit{velocity.x_m / speed, velocity.y_m / speed};
  if (has_prediction) {
    const double lag =
        (predicted_W.x_m - m.X_WP.x_m) * unit.x_m + (predicted_W.y_m - m.X_WP.y_m) * unit.y_m;
    speed = std::max(0.0, speed + config.planner.along_track_gain *
                                      std::clamp(lag, -kMaxAlongTrackErrorM, kMaxAlongTrackErrorM));
  }
  bool aligned = true;
  for (size_t i = 0; i < team.size(); ++i) {
    // A robot facing away from the travel direction drives backwards instead of turning round.
    const double forward = WrapAngle(direction - m.X_WR[i].yaw_rad);
    signs[i] = std::abs(forward) <= kPi / 2 ? 1 : -1;
    const double e = signs[i] > 0 ? forward : WrapAngle(forward + kPi);
    const double tolerance = config.planner.heading_tolerance_rad *
                             (phase == Phase::kDrive ? execution.realign_factor : 1.0);
    if (std::abs(e) > tolerance) aligned = false;
    motions[i].heading_W_rad = WrapAngle(m.X_WR[i].yaw_rad + e);
    motions[i].twist = {signs[i] * speed, config.planner.heading_gain * e};
  }
  phase = aligned ? Phase::kDrive : Phase::kAlign;
  if (phase == Phase::kAlign) {
    has_prediction = false;
    for (size_t i = 0; i < team.size(); ++i) {
      Pivot(i, motions[i].heading_W_rad, WrapAngle(motions[i].heading_W_rad - m.X_WR[i].yaw_rad));
    }
    return;
  }
  DriveMotions();
  const double advanced_s = drive_fraction / config.planner.control_rate_hz;
  predicted_W = {m.X_WP.x_m + unit.x_m * speed * advanced_s,
                 m.X_WP.y_m + unit.y_m * speed * advanced_s};
  has_prediction = true;
}

// DRIVE for every member with motions[i].twist, slowed by one common factor so that no wheel
// and no agent limit is exceeded and the formation stays rigid.
void OnlineController::Impl::DriveMotions() {
  std::vector<RobotSpec> specs;
  for (const Member& member : team) specs.push_back(member.spec);
  double factor = TeamSaturationFactor(motions, specs);
  for (size_t i = 0; i < team.size(); ++i) {
    const RobotConfig& r = *team[i].config;
    factor = std::max(factor, std::abs(motions[i].twist.linear_mps) / r.max_linear_mps);
    factor = std::max(factor, std::abs(motions[i].twist.angular_radps) / r.max_angular_radps);
  }
  for (size_t i = 0; i < team.size(); ++i) {
    const Twist2& t = motions[i].twist;
    Command(team[i], msg::RobotMode::kDrive, {t.linear_mps / factor, t.angular_radps / factor},
            motions[i].heading_W_rad);
  }
  drive_fraction = 1.0 / factor;
}

// Robot i turns in place toward heading_W (closed loop: the rate follows the measured error);
// a robot already within tolerance waits with STOP.
void OnlineController::Impl::Pivot(size_t i, double heading_W, double error_rad) {
  Member& member = team[i];
  if (std::abs(error_rad) <= config.planner.heading_tolerance_rad) {
    Command(member, msg::RobotMode::kStop, {}, heading_W);
    return;
  }
  const RobotSpec& s = member.spec;
  const double limit = std::min(execution.pivot_speed_fraction * s.wheel_radius_m *
                                    s.max_wheel_speed_radps / (0.5 * s.wheel_separation_m),
                                member.config->max_angular_radps);
  const double rate = std::clamp(config.planner.heading_gain * error_rad, -limit, limit);
  Command(member, msg::RobotMode::kPivot, {0.0, rate}, heading_W);
}

void OnlineController::Impl::StopAll(double heading_rad) {
  out->commands.clear();
  for (Member& m : team) Command(m, msg::RobotMode::kStop, {}, heading_rad);
}

void OnlineController::Impl::Command(Member& member, msg::RobotMode mode, const Twist2& twist,
                                     double heading_rad) {
  if (member.sequence == 0) {
    // Above any sequence an earlier run of the planner sent (50 per second), so an agent that
    // still holds one accepts a restarted planner's commands.
    member.sequence = static_cast<uint64_t>(std::max<int64_t>(now.wall_ns / 1000, 1));
  }
  msg::RobotCommand c;
  c.robot_id = member.config->id;
  c.sequence_number = member.sequence++;
  c.created_at_ns = now.wall_ns;
  c.mode = mode;
  c.twist = twist;
  c.target_heading_rad = WrapAngle(heading_rad);
  c.expires_ns = now.wall_ns + Nanoseconds(config.planner.command_expiry_s);
  c.source_frame_number = frame_number;
  c.latency = latency;  // command_written_ns: set by whoever writes it to DDS
  out->commands.push_back(c);
}

void OnlineController::Impl::TickStopping(const OnlineInputs& in) {
  if (now.mono_ns < end_at_ns) {
    StopAll(0.0);
    return;
  }
  if (state != OnlineState::kRecover) {
    done = true;
    return;
  }
  if (wait_until_ns >= 0 && !LostRobotsBack(in)) return;
  const Measurement m = internal::Measure(config.payload_mocap_body, Members(), in.mocap);
  const std::string stale =
      internal::MocapStale(in.mocap, now.mono_ns, config.planner.mocap_timeout_s);
  if (!m.ok || !stale.empty()) {
    StopAll(0.0);  // wait for mocap to re-measure the remaining formation
    return;
  }
  StartMission(m, /*check_formation=*/false);
  StopAll(m.X_WP.yaw_rad);
}

// on_robot_loss wait: true once every member is healthy and ready again; until then STOP, and
// kStopped (exit 3) when they are not back by wait_until_ns.
bool OnlineController::Impl::LostRobotsBack(const OnlineInputs& in) {
  std::vector<std::string> problems;
  for (const Member& m : team) {
    const std::string problem = internal::StartProblem(*m.config, in, now.mono_ns, config.planner);
    if (!problem.empty()) problems.push_back(problem);
  }
  if (problems.empty()) {
    wait_until_ns = -1;
    Event("lost robots back: every agent ready again");
    return true;
  }
  if (now.mono_ns > wait_until_ns) {
    End(OnlineState::kStopped, kExitFault,
        lost_what + "; not back within " + Fixed(config.planner.start_timeout_s, 1) +
            " s (start_timeout_s): " + internal::Join(problems, "; "));
  }
  StopAll(0.0);
  return false;
}

OnlineController::OnlineController(const TeamConfig& config, const ExecutionOptions& execution)
    : impl_(std::make_unique<Impl>(config, execution)) {}

OnlineController::~OnlineController() = default;

OnlineOutputs OnlineController::Tick(const OnlineTime& now, const OnlineInputs& inputs) {
  const auto started = std::chrono::steady_clock::now();
  OnlineOutputs out;
  Impl& s = *impl_;
  s.out = &out;
  s.now = now;
  if (s.start_ns < 0) s.start_ns = now.mono_ns;
  if (inputs.mocap.has_frame) {
    s.frame_number = inputs.mocap.frame.frame_number;
    s.latency = {inputs.mocap.frame.received_time_ns, inputs.mocap.frame.written_time_ns,
                 inputs.mocap.received_wall_ns, now.wall_ns, 0};
  }
  s.motions.resize(s.team.size());
  s.signs.resize(s.team.size());
  out.status.termination = msg::PlanTermination::kStopped;
  if (!s.done) {
    switch (s.state) {
      case OnlineState::kWaitForTeam:
        s.TickWait(inputs);
        break;
      case OnlineState::kCheckFormation:
        s.TickCheckFormation(inputs);
        break;
      case OnlineState::kRunning:
      case OnlineState::kHold:
        s.TickMission(inputs);
        break;
      case OnlineState::kRecover:
      case OnlineState::kGoal:
      case OnlineState::kStopped:
        s.TickStopping(inputs);
        break;
    }
  }
  if (s.done) out.commands.clear();
  s.last_tick_ns = now.mono_ns;
  internal::FillStatus(s.state, s.reason, s.config.planner.steps, now.wall_ns, s.frame_number,
                       &out.status);
  if (s.stamped_state != s.state) {
    s.stamped_state = s.state;
    s.state_since_ns = now.wall_ns;
  }
  out.status.state_since_ns = s.state_since_ns;
  out.status.tick_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  s.out = nullptr;
  return out;
}

double OnlineController::WarmUp() {
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<Planner> scratch =
      MakePlanner(impl_->config.planner.method, impl_->planner_options);
  const Pose2& goal = impl_->config.planner.goal;
  const Task task = impl_->MissionTask({goal.x_m - 1.0, goal.y_m, goal.yaw_rad});
  scratch->Reset(task);
  for (int i = 0; i < 3; ++i) scratch->Plan({task.start_W, 0, 0.0});
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void OnlineController::Abort(int exit_code, const std::string& why) {
  Impl& s = *impl_;
  if (s.done || s.state == OnlineState::kGoal || s.state == OnlineState::kStopped) return;
  OnlineOutputs unused;
  s.out = &unused;
  s.End(OnlineState::kStopped, exit_code, why);
  s.out = nullptr;
}

OnlineState OnlineController::state() const { return impl_->state; }
bool OnlineController::done() const { return impl_->done; }
int OnlineController::exit_code() const { return impl_->exit_code; }
const std::string& OnlineController::exit_message() const { return impl_->exit_message; }
int OnlineController::solves() const { return impl_->solves; }

std::vector<uint32_t> OnlineController::team() const {
  std::vector<uint32_t> ids;
  for (const auto& m : impl_->team) ids.push_back(m.config->id);
  return ids;
}

std::vector<Vec2> OnlineController::formation() const {
  std::vector<Vec2> offsets;
  for (const auto& m : impl_->team) offsets.push_back(m.spec.offset_P);
  return offsets;
}

}  // namespace haul::planner
