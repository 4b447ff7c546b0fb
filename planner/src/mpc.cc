#include "haul/planner/mpc.h"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "mpc_problem.h"

namespace haul::planner {
namespace internal {

Vec2 MpcStage::X(const double* z, int i) const {
  if (i == 0) return x0;
  return {z[2 * (i - 1)], z[2 * (i - 1) + 1]};
}

Vec2 MpcStage::V(const double* z, int i) const {
  const int base = 2 * horizon();
  return {z[base + 2 * i], z[base + 2 * i + 1]};
}

namespace {

// Index of x_i's first component in z (i >= 1), and of v_i's.
int XIndex(int i) { return 2 * (i - 1); }
int VIndex(const MpcStage& s, int i) { return 2 * s.horizon() + 2 * i; }

// Distance from obstacle o to the segment a -> b and its gradients with respect to a and b.
// The closest-point parameter t is held fixed (envelope theorem), which is exact wherever the
// distance is differentiable; at d = 0 the gradient is set to zero, never divided by zero.
double SegmentClearance(const Vec2& a, const Vec2& b, const Vec2& o, Vec2* d_a, Vec2* d_b) {
  double t = 0.0;
  const double d = SegmentDistance(a, b, o, &t);
  const Vec2 p{a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)};
  Vec2 n{0.0, 0.0};
  if (d > 1e-12) n = {(p.x_m - o.x_m) / d, (p.y_m - o.y_m) / d};
  *d_a = {(1.0 - t) * n.x_m, (1.0 - t) * n.y_m};
  *d_b = {t * n.x_m, t * n.y_m};
  return d;
}

void AddSquared(double w, const Vec2& r, double* cost, double* g, int index, double sign = 1.0) {
  *cost += w * (r.x_m * r.x_m + r.y_m * r.y_m);
  if (g != nullptr && index >= 0) {
    g[index] += sign * 2.0 * w * r.x_m;
    g[index + 1] += sign * 2.0 * w * r.y_m;
  }
}

Vec2 Sub(const Vec2& a, const Vec2& b) { return {a.x_m - b.x_m, a.y_m - b.y_m}; }

}  // namespace

double MpcStage::Cost(const double* z, double* g) const {
  const int h = horizon();
  if (g != nullptr) std::fill(g, g + dimension(), 0.0);
  double cost = 0.0;
  for (int i = 1; i <= h; ++i) AddSquared(w_state, Sub(X(z, i), x_ref[i - 1]), &cost, g, XIndex(i));
  AddSquared(w_terminal, Sub(X(z, h), terminal_ref), &cost, g, XIndex(h));
  for (int i = 0; i < h; ++i)
    AddSquared(w_control, Sub(V(z, i), v_ref[i]), &cost, g, VIndex(*this, i));
  if (w_motion > 0.0) {
    for (int i = 0; i < h; ++i) {
      const Vec2 vi = V(z, i);
      const Vec2 r{X(z, i + 1).x_m - X(z, i).x_m - dt_s[i] * vi.x_m,
                   X(z, i + 1).y_m - X(z, i).y_m - dt_s[i] * vi.y_m};
      AddSquared(w_motion, r, &cost, g, XIndex(i + 1));
      if (g != nullptr) {
        if (i > 0) {
          g[XIndex(i)] -= 2.0 * w_motion * r.x_m;
          g[XIndex(i) + 1] -= 2.0 * w_motion * r.y_m;
        }
        g[VIndex(*this, i)] -= 2.0 * w_motion * dt_s[i] * r.x_m;
        g[VIndex(*this, i) + 1] -= 2.0 * w_motion * dt_s[i] * r.y_m;
      }
    }
  }
  if (w_obstacle > 0.0) {
    for (int i = 1; i <= h; ++i) {
      for (const MpcObstacle& o : obstacles) {
        Vec2 d_a, d_b;
        const double d = SegmentClearance(X(z, i - 1), X(z, i), o.center, &d_a, &d_b);
        if (d >= o.radius_m) continue;
        const double e = 1.0 - d / o.radius_m;
        cost += w_obstacle * e * e;
        if (g == nullptr) continue;
        const double k = -2.0 * w_obstacle * e / o.radius_m;  // d cost / d distance
        if (i > 1) {
          g[XIndex(i - 1)] += k * d_a.x_m;
          g[XIndex(i - 1) + 1] += k * d_a.y_m;
        }
        g[XIndex(i)] += k * d_b.x_m;
        g[XIndex(i) + 1] += k * d_b.y_m;
      }
    }
  }
  return cost;
}

void MpcStage::MotionResiduals(const double* z, double* result, double* jac) const {
  const int h = horizon(), n = dimension();
  if (jac != nullptr) std::fill(jac, jac + num_equalities() * n, 0.0);
  for (int i = 0; i < h; ++i) {
    const Vec2 vi = V(z, i);
    result[2 * i] = X(z, i + 1).x_m - X(z, i).x_m - dt_s[i] * vi.x_m;
    result[2 * i + 1] = X(z, i + 1).y_m - X(z, i).y_m - dt_s[i] * vi.y_m;
    if (jac == nullptr) continue;
    for (int c = 0; c < 2; ++c) {
      double* row = jac + (2 * i + c) * n;
      row[XIndex(i + 1) + c] = 1.0;
      if (i > 0) row[XIndex(i) + c] = -1.0;
      row[VIndex(*this, i) + c] = -dt_s[i];
    }
  }
}

void MpcStage::ClearanceConstraints(const double* z, double* result, double* jac) const {
  const int h = horizon(), n = dimension();
  if (jac != nullptr) std::fill(jac, jac + num_inequalities() * n, 0.0);
  int row = 0;
  for (int i = 1; i <= h; ++i) {
    for (const MpcObstacle& o : obstacles) {
      Vec2 d_a, d_b;
      const double d = SegmentClearance(X(z, i - 1), X(z, i), o.center, &d_a, &d_b);
      result[row] = o.radius_m - d;
      if (jac != nullptr) {
        double* r = jac + row * n;
        if (i > 1) {
          r[XIndex(i - 1)] = -d_a.x_m;
          r[XIndex(i - 1) + 1] = -d_a.y_m;
        }
        r[XIndex(i)] = -d_b.x_m;
        r[XIndex(i) + 1] = -d_b.y_m;
      }
      ++row;
    }
  }
}

}  // namespace internal

namespace {

using SteadyClock = std::chrono::steady_clock;

double ObjectiveThunk(unsigned, const double* z, double* g, void* data) {
  return static_cast<const internal::MpcStage*>(data)->Cost(z, g);
}

void EqualityThunk(unsigned, double* result, unsigned, const double* z, double* g, void* data) {
  static_cast<const internal::MpcStage*>(data)->MotionResiduals(z, result, g);
}

void InequalityThunk(unsigned, double* result, unsigned, const double* z, double* g, void* data) {
  static_cast<const internal::MpcStage*>(data)->ClearanceConstraints(z, result, g);
}

nlopt_algorithm LocalAlgorithm(MpcLocalOptimizer o) {
  switch (o) {
    case MpcLocalOptimizer::kLbfgs:
      return NLOPT_LD_LBFGS;
    case MpcLocalOptimizer::kSlsqp:
      return NLOPT_LD_SLSQP;
    case MpcLocalOptimizer::kMma:
      return NLOPT_LD_MMA;
  }
  return NLOPT_LD_LBFGS;
}

// Owns an nlopt_opt.
class Nlopt {
 public:
  Nlopt(nlopt_algorithm algorithm, unsigned n) : opt_(nlopt_create(algorithm, n)) {
    if (opt_ == nullptr) throw std::runtime_error("mpc: nlopt_create failed");
  }
  ~Nlopt() { nlopt_destroy(opt_); }
  Nlopt(const Nlopt&) = delete;
  Nlopt& operator=(const Nlopt&) = delete;
  nlopt_opt get() const { return opt_; }

 private:
  nlopt_opt opt_;
};

void SetTolerances(nlopt_opt opt, const MpcOptions& o) {
  nlopt_set_ftol_rel(opt, o.relative_tolerance);
  nlopt_set_xtol_rel(opt, o.relative_tolerance);
  nlopt_set_ftol_abs(opt, o.absolute_tolerance);
}

}  // namespace

bool MpcOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (horizon_steps < 1 || horizon_steps > 1000) {
    return fail("horizon_steps must be in 1..1000, got " + std::to_string(horizon_steps));
  }
  for (auto [name, w] :
       {std::pair{"weights.state", weights.state}, std::pair{"weights.terminal", weights.terminal},
        std::pair{"weights.control", weights.control}, std::pair{"weights.motion", weights.motion},
        std::pair{"weights.obstacle", weights.obstacle}}) {
    if (!std::isfinite(w) || w < 0.0) {
      return fail(std::string(name) + " must be >= 0, got " + std::to_string(w));
    }
  }
  if (formulation == MpcFormulation::kPenalty && weights.motion <= 0.0) {
    return fail("weights.motion must be > 0 for the penalty formulation, got " +
                std::to_string(weights.motion));
  }
  for (auto [name, t] : {std::pair{"relative_tolerance", relative_tolerance},
                         std::pair{"absolute_tolerance", absolute_tolerance},
                         std::pair{"constraint_tolerance", constraint_tolerance},
                         std::pair{"time_budget_s", time_budget_s}}) {
    if (!std::isfinite(t) || t <= 0.0) {
      return fail(std::string(name) + " must be > 0, got " + std::to_string(t));
    }
  }
  if (max_evaluations < 1) {
    return fail("max_evaluations must be >= 1, got " + std::to_string(max_evaluations));
  }
  return problem.IsValid(error);
}

std::vector<std::string> MpcMethods() { return {"mpc-c-g", "mpc-c-gf", "mpc-p-g", "mpc-p-gf"}; }

MpcOptions MpcPresetOptions(std::string_view method, const ProblemOptions& problem) {
  MpcOptions o;
  o.problem = problem;
  if (method == "mpc-c-g" || method == "mpc-c-gf") {
    o.formulation = MpcFormulation::kConstrained;
    o.weights = {1.0, 1e3, 1e-3, 0.0, 0.0};
    o.relative_tolerance = o.absolute_tolerance = o.constraint_tolerance = 1e-4;
  } else if (method == "mpc-p-g" || method == "mpc-p-gf") {
    o.formulation = MpcFormulation::kPenalty;
    o.weights = {1.0, 1.0, 1.0, 0.1, 1.0};
    o.relative_tolerance = o.absolute_tolerance = o.constraint_tolerance = 1e-2;
  } else {
    std::string known;
    for (const std::string& m : MpcMethods()) known += (known.empty() ? "" : ", ") + m;
    throw std::invalid_argument("unknown MPC method '" + std::string(method) +
                                "' (known: " + known + ")");
  }
  o.algorithm = method.substr(method.size() - 2) == "gf" ? MpcAlgorithm::kGradientFree
                                                         : MpcAlgorithm::kGradient;
  return o;
}

struct MpcPlanner::Impl {
  std::string method;
  MpcOptions options;
  Task task;
  std::vector<Pose2> reference;
  std::vector<double> previous;  // last solution z, for the warm start
  int previous_step = -1;

  internal::MpcStage BuildStage(const PlanRequest& request) const;
  std::vector<double> WarmStart(const internal::MpcStage& stage, int step) const;
  void SelectObstacles(const std::vector<double>& z0, internal::MpcStage* stage) const;
  double Solve(const internal::MpcStage& stage, std::vector<double>* z, SolveSummary* s) const;
};

internal::MpcStage MpcPlanner::Impl::BuildStage(const PlanRequest& request) const {
  const int N = task.steps, h = options.horizon_steps, k = request.step;
  const double Ts = options.problem.time_step_s;
  internal::MpcStage s;
  s.x0 = Position(request.measured_W);
  s.w_state = options.weights.state;
  s.w_terminal = options.weights.terminal;
  s.w_control = options.weights.control;
  if (options.formulation == MpcFormulation::kPenalty) {
    s.w_motion = options.weights.motion;
    s.w_obstacle = options.weights.obstacle;
  }
  for (int i = 0; i < h; ++i) {
    const double dt = (i == 0 && request.first_interval_s > 0.0) ? request.first_interval_s : Ts;
    s.dt_s.push_back(dt);
    const Vec2 from = i == 0 ? s.x0 : Position(reference[std::min(k + i, N)]);
    const Vec2 to = Position(reference[std::min(k + i + 1, N)]);
    s.x_ref.push_back(to);
    // Beyond the terminal step the reference control is the displacement left to the goal.
    s.v_ref.push_back(k + i < N ? Vec2{(to.x_m - Position(reference[k + i]).x_m) / Ts,
                                       (to.y_m - Position(reference[k + i]).y_m) / Ts}
                                : Vec2{(to.x_m - from.x_m) / dt, (to.y_m - from.y_m) / dt});
  }
  s.terminal_ref =
      options.terminal_target == MpcTerminalTarget::kGoal ? Position(task.goal_W) : s.x_ref.back();
  return s;
}

std::vector<double> MpcPlanner::Impl::WarmStart(const internal::MpcStage& s, int step) const {
  const int h = s.horizon();
  std::vector<double> z(s.dimension());
  // Positions: the previous solution shifted by one step where it exists, else the reference.
  for (int i = 1; i <= h; ++i) {
    Vec2 x = s.x_ref[i - 1];
    if (!previous.empty() && previous_step == step - 1 && i < h) {
      x = s.X(previous.data(), i + 1);
    }
    z[2 * (i - 1)] = x.x_m;
    z[2 * (i - 1) + 1] = x.y_m;
  }
  // Velocities consistent with the motion model, so MPC-C starts feasible.
  for (int i = 0; i < h; ++i) {
    const Vec2 a = s.X(z.data(), i), b = s.X(z.data(), i + 1);
    z[2 * h + 2 * i] = (b.x_m - a.x_m) / s.dt_s[i];
    z[2 * h + 2 * i + 1] = (b.y_m - a.y_m) / s.dt_s[i];
  }
  return z;
}

// Same rule as the factor graph: an obstacle counts when the warm start or the reference of
// the horizon comes within its safety radius plus the activation margin.
void MpcPlanner::Impl::SelectObstacles(const std::vector<double>& z0, internal::MpcStage* s) const {
  const ProblemOptions& p = options.problem;
  for (const Obstacle& o : task.obstacles) {
    const double R = p.system_radius_m + p.safety_margin_m + o.radius_m;
    bool active = false;
    for (int i = 1; i <= s->horizon() && !active; ++i) {
      const Vec2 ref_from = i == 1 ? s->x0 : s->x_ref[i - 2];
      const double d =
          std::min(SegmentDistance(s->X(z0.data(), i - 1), s->X(z0.data(), i), o.center_W),
                   SegmentDistance(ref_from, s->x_ref[i - 1], o.center_W));
      active = d < R + p.activation_margin_m;
    }
    if (active) s->obstacles.push_back({o.center_W, R});
  }
}

double MpcPlanner::Impl::Solve(const internal::MpcStage& s, std::vector<double>* z,
                               SolveSummary* summary) const {
  const unsigned n = static_cast<unsigned>(s.dimension());
  const bool gradient = options.algorithm == MpcAlgorithm::kGradient;
  Nlopt opt(gradient ? NLOPT_AUGLAG : NLOPT_LN_COBYLA, n);
  Nlopt local(LocalAlgorithm(options.local_optimizer), n);
  const internal::MpcStage* data = &s;
  nlopt_set_min_objective(opt.get(), ObjectiveThunk, const_cast<internal::MpcStage*>(data));
  SetTolerances(opt.get(), options);
  nlopt_set_maxeval(opt.get(), options.max_evaluations);
  nlopt_set_maxtime(opt.get(), options.time_budget_s);
  if (gradient) {
    SetTolerances(local.get(), options);
    nlopt_set_maxeval(local.get(), options.max_evaluations);
    nlopt_set_local_optimizer(opt.get(), local.get());
  } else {
    std::vector<double> step(n, 0.05);                               // m for positions
    for (unsigned i = 2 * s.horizon(); i < n; ++i) step[i] = 0.005;  // m/s for velocities
    nlopt_set_initial_step(opt.get(), step.data());
  }
  if (options.formulation == MpcFormulation::kConstrained) {
    std::vector<double> eq_tol(s.num_equalities(), options.constraint_tolerance);
    nlopt_add_equality_mconstraint(opt.get(), eq_tol.size(), EqualityThunk,
                                   const_cast<internal::MpcStage*>(data), eq_tol.data());
    if (s.num_inequalities() > 0) {
      std::vector<double> in_tol(s.num_inequalities(), options.constraint_tolerance);
      nlopt_add_inequality_mconstraint(opt.get(), in_tol.size(), InequalityThunk,
                                       const_cast<internal::MpcStage*>(data), in_tol.data());
    }
  }
  summary->initial_cost = s.Cost(z->data(), nullptr);
  double f = 0.0;
  const auto start = SteadyClock::now();
  const nlopt_result result = nlopt_optimize(opt.get(), z->data(), &f);
  summary->solve_time_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
  summary->iterations = nlopt_get_numevals(opt.get());
  summary->final_cost = f;
  summary->termination = nlopt_result_to_string(result);
  summary->usable =
      result > 0 && std::all_of(z->begin(), z->end(), [](double v) { return std::isfinite(v); });
  summary->active_obstacle_terms = static_cast<int>(s.obstacles.size()) * s.horizon();
  summary->residual_blocks = s.num_equalities() + s.num_inequalities();
  return f;
}

// The MPC baselines have no footprint terms: given footprints, they plan with the bubble that
// covers the payload's disc and every robot's.
ProblemOptions BubbleOnly(ProblemOptions p) {
  for (const Vec2& offset : p.robot_offsets_P) {
    p.system_radius_m = std::max(p.system_radius_m, Norm(offset) + p.robot_radius_m);
  }
  p.robot_offsets_P.clear();
  return p;
}

MpcPlanner::MpcPlanner(std::string method, const MpcOptions& options)
    : impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("MpcPlanner: " + error);
  impl_->method = std::move(method);
  impl_->options = options;
  impl_->options.problem = BubbleOnly(options.problem);
}

MpcPlanner::~MpcPlanner() = default;

std::string_view MpcPlanner::name() const { return impl_->method; }

void MpcPlanner::Reset(const Task& task) {
  std::string error;
  if (!task.IsValid(&error)) throw std::invalid_argument("MpcPlanner: " + error);
  impl_->task = task;
  impl_->reference = PlanningReference(task, impl_->options.problem);
  impl_->previous.clear();
  impl_->previous_step = -1;
}

PlanResult MpcPlanner::Plan(const PlanRequest& request) {
  Impl& m = *impl_;
  internal::MpcStage stage = m.BuildStage(request);
  std::vector<double> z = m.WarmStart(stage, request.step);
  m.SelectObstacles(z, &stage);
  PlanResult out;
  m.Solve(stage, &z, &out.summary);
  if (out.summary.usable) {
    m.previous = z;
    m.previous_step = request.step;
  }
  const int N = m.task.steps;
  const Vec2 v0 = out.summary.usable ? stage.V(z.data(), 0) : Vec2{0.0, 0.0};
  // Heading is not part of the MPC model: it follows the reference heading, as in the FG.
  const double yaw_next = m.reference[std::min(request.step + 1, N)].yaw_rad;
  out.controls_W.push_back(
      {v0.x_m, v0.y_m, WrapAngle(yaw_next - request.measured_W.yaw_rad) / stage.dt_s[0]});
  out.poses_W.push_back(request.measured_W);
  for (int i = 1; i <= stage.horizon(); ++i) {
    const Vec2 x = stage.X(z.data(), i);
    out.poses_W.push_back({x.x_m, x.y_m, m.reference[std::min(request.step + i, N)].yaw_rad});
    if (i < stage.horizon()) {
      const Vec2 v = stage.V(z.data(), i);
      out.controls_W.push_back({v.x_m, v.y_m, 0.0});
    }
  }
  return out;
}

}  // namespace haul::planner
