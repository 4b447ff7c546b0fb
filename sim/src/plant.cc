#include "haul/sim/plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "haul/common/assert.h"
#include "haul/common/checks.h"
#include "haul/natnet/natnet.h"
#include "haul/sim/team_sim.h"
#include "plant_axis.h"
#include "plant_mocap.h"

namespace haul::sim {
namespace {

// An event that lasts: a dropout, a flood or a drop window.
struct Window {
  PlantEvent event;
  int64_t start_ns = 0;
  int64_t end_ns = 0;
  uint64_t sent = 0;  // can_flood: frames sent so far
};

int64_t ToNs(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

std::vector<WheelAxis> MakeAxes(const TeamConfig& team, const PlantMotorOptions& m) {
  std::vector<WheelAxis> axes;
  for (const RobotConfig& r : team.robots) {
    for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
      WheelAxisOptions o;
      o.robot_id = r.id;
      o.side = side;
      o.axis.node_id = side == WheelSide::kLeft ? r.can.left_node_id : r.can.right_node_id;
      o.axis.heartbeat_period_s = m.heartbeat_period_s;
      o.axis.encoder_period_s = m.encoder_period_s;
      o.axis.vel_ramp_rev_s2 = m.vel_ramp_rev_s2;
      o.watchdog_timeout_s = m.watchdog_timeout_s;
      const int direction = side == WheelSide::kLeft ? r.left_direction : r.right_direction;
      o.motor_rev_per_wheel_rad = r.gear_ratio * direction / (2.0 * kPi);
      axes.emplace_back(o);
    }
  }
  return axes;
}

TeamSim MakeTeamSim(const TeamConfig& team, const PlantScenario& s, const PlantOptions& o) {
  std::vector<planner::RobotSpec> specs;
  for (size_t i = 0; i < team.robots.size(); ++i) {
    planner::RobotSpec spec;
    spec.offset_P = s.formation_P.at(i);
    spec.wheel_radius_m = team.robots[i].wheel_radius_m;
    spec.wheel_separation_m = team.robots[i].wheel_separation_m;
    spec.max_wheel_speed_radps = team.robots[i].max_wheel_speed_radps;
    specs.push_back(spec);
  }
  TeamSimOptions t;
  t.dt_s = o.integration_step_s;
  t.motor_time_constant_s = s.motors.lag_s;
  t.wheel_speed_noise_radps = 0.0;  // the plant adds it where the motor turns (NoisyWheel)
  t.slip_fraction = s.motors.slip_fraction;
  t.robot_start_yaw_rad = s.robot_start_yaw_rad;
  t.seed = o.seed;
  return TeamSim(std::move(specs), s.start_W, t);
}

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof(text), fmt, a, b, c);
  return text;
}

}  // namespace

bool PlantOptions::IsValid(std::string* error) const {
  return CheckPositive("plant.integration_step_s", integration_step_s, error) &&
         (integration_step_s <= 0.1 ||
          FailWith(error, "plant.integration_step_s must be <= 0.1, got " +
                              FormatValue(integration_step_s)));
}

struct Plant::Impl {
  Impl(const TeamConfig& t, const PlantScenario& s, const PlantOptions& o)
      : team(t),
        scenario(s),
        axes(MakeAxes(t, s.motors)),
        sim(MakeTeamSim(t, s, o)),
        mocap(s.mocap, t.robots.size() + 1, o.seed * 2654435761u + 1),
        drop_rng(o.seed * 40503u + 2),
        noise_rng(o.seed * 69069u + 3),
        clearance(s.obstacles.size() * (t.robots.size() + 1),
                  {std::numeric_limits<double>::infinity(), 0.0}),
        inside(clearance.size(), 0) {}

  void ApplyDueEvents();
  void Apply(const PlantEvent& e);
  void EndWindows();
  std::vector<std::pair<int64_t, int64_t>> Dropouts() const;
  bool Drop();
  void Flood(std::vector<can::CanFrame>* out);
  double NoisyWheel(const WheelAxis& axis);
  void MoveAndEmit(double dt_s, std::vector<can::CanFrame>* out);
  void CheckObstacles();
  std::vector<Pose2> Poses() const;
  WheelAxis& Axis(uint32_t robot_id, WheelSide side);

  TeamConfig team;
  PlantScenario scenario;
  std::vector<WheelAxis> axes;  // robot i: [2i] left, [2i + 1] right
  TeamSim sim;
  MocapStream mocap;
  EventLog log;
  PlantCounters counters;
  std::mt19937_64 drop_rng;
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  std::mt19937_64 noise_rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  size_t next_event = 0;
  bool started = false;
  int64_t now_ns = 0;
  std::vector<Window> windows;
  std::vector<std::pair<int64_t, size_t>> silence_ends;  // (end, axis index)
  std::vector<std::pair<double, double>> clearance;      // (metres, t_s) per obstacle x body
  std::vector<char> inside;
};

WheelAxis& Plant::Impl::Axis(uint32_t robot_id, WheelSide side) {
  for (size_t i = 0; i < team.robots.size(); ++i) {
    if (team.robots[i].id == robot_id) return axes[2 * i + static_cast<size_t>(side)];
  }
  HAUL_UNREACHABLE("robot " + std::to_string(robot_id) +
                   " is not in the team: Plant's constructor checks every event's robot");
}

void Plant::Impl::ApplyDueEvents() {
  while (next_event < scenario.events.size() &&
         ToNs(scenario.events[next_event].time_s) <= now_ns) {
    Apply(scenario.events[next_event++]);
  }
  for (auto it = silence_ends.begin(); it != silence_ends.end();) {
    if (it->first > now_ns) {
      ++it;
      continue;
    }
    axes[it->second].SetSilent(false, now_ns, &log);
    it = silence_ends.erase(it);
  }
}

namespace {

// The log fields of an event that lasts a while (mocap_dropout, can_flood, can_drop).
EventLog::Fields WindowFields(const PlantEvent& e) {
  EventLog::Fields f = {{"type", std::string(PlantEventTypeName(e.type))},
                        {"duration_s", Format("%g", e.duration_s)}};
  if (e.type == PlantEventType::kCanFlood) {
    f.push_back({"rate_hz", Format("%g", e.rate_hz)});
    f.push_back({"can_id", Format("%g", static_cast<double>(e.can_id))});
    f.push_back({"error_every", std::to_string(e.error_every)});
  }
  if (e.type == PlantEventType::kCanDrop) f.push_back({"fraction", Format("%g", e.fraction)});
  return f;
}

}  // namespace

void Plant::Impl::Apply(const PlantEvent& e) {
  const std::string name(PlantEventTypeName(e.type));
  switch (e.type) {
    case PlantEventType::kPush:
      sim.Push(e.push_W);
      log.Add(now_ns, "event",
              {{"type", name}, {"dx_m", Format("%g", e.push_W.x_m)},
               {"dy_m", Format("%g", e.push_W.y_m)}});
      break;
    case PlantEventType::kControllerSilent: {
      WheelAxis& axis = Axis(e.robot_id, e.side);
      axis.SetSilent(true, now_ns, &log);
      if (e.duration_s > 0.0) {
        silence_ends.emplace_back(now_ns + ToNs(e.duration_s),
                                  static_cast<size_t>(&axis - axes.data()));
      }
      break;
    }
    case PlantEventType::kControllerError: {
      WheelAxis& axis = Axis(e.robot_id, e.side);
      EventLog::Fields fields = axis.Name();
      fields.insert(fields.begin(), {"type", name});
      log.Add(now_ns, "event", fields);
      axis.SetAxisError(e.axis_error, now_ns, &log);
      break;
    }
    case PlantEventType::kRobotRemoved:
      for (size_t i = 0; i < team.robots.size(); ++i) {
        if (team.robots[i].id == e.robot_id) sim.Remove(i);
      }
      log.Add(now_ns, "event", {{"type", name}, {"robot", std::to_string(e.robot_id)}});
      break;
    case PlantEventType::kMocapDropout:
    case PlantEventType::kCanFlood:
    case PlantEventType::kCanDrop:
      windows.push_back({e, now_ns, now_ns + ToNs(e.duration_s), 0});
      log.Add(now_ns, "event", WindowFields(e));
      break;
  }
}

void Plant::Impl::EndWindows() {
  for (auto it = windows.begin(); it != windows.end();) {
    if (it->end_ns > now_ns) {
      ++it;
      continue;
    }
    log.Add(now_ns, "event_end", {{"type", std::string(PlantEventTypeName(it->event.type))}});
    it = windows.erase(it);
  }
}

// The dropouts as scheduled, so that a late tick does not shift them.
std::vector<std::pair<int64_t, int64_t>> Plant::Impl::Dropouts() const {
  std::vector<std::pair<int64_t, int64_t>> dropouts;
  for (const Window& w : windows) {
    if (w.event.type == PlantEventType::kMocapDropout) {
      dropouts.emplace_back(ToNs(w.event.time_s), ToNs(w.event.time_s + w.event.duration_s));
    }
  }
  return dropouts;
}

bool Plant::Impl::Drop() {
  double fraction = 0.0;
  for (const Window& w : windows) {
    if (w.event.type == PlantEventType::kCanDrop) fraction = std::max(fraction, w.event.fraction);
  }
  return fraction > 0.0 && uniform(drop_rng) < fraction;
}

namespace {

// The flood's frame number `n`: a foreign data frame, or (every error_every-th) an error frame
// of class controller problem, TX error warning (linux/can/error.h: CAN_ERR_CRTL, data[1]
// CAN_ERR_CRTL_TX_WARNING), which SocketCAN delivers only to sockets that ask for errors.
can::CanFrame FloodFrame(const PlantEvent& e, uint64_t n) {
  can::CanFrame f;
  f.len = 8;
  if (e.error_every > 0 && n % e.error_every == e.error_every - 1) {
    f.error = true;
    f.id = 0x004;    // CAN_ERR_CRTL
    f.data[1] = 0x08;  // CAN_ERR_CRTL_TX_WARNING
    return f;
  }
  f.id = e.can_id;
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<uint8_t>(n >> (8 * i));
  return f;
}

}  // namespace

void Plant::Impl::Flood(std::vector<can::CanFrame>* out) {
  for (Window& w : windows) {
    if (w.event.type != PlantEventType::kCanFlood) continue;
    // Exactly rate x duration frames, the last ones at the tick that ends the window.
    const double elapsed_s = static_cast<double>(std::min(now_ns, w.end_ns) - w.start_ns) * 1e-9;
    const auto total = static_cast<uint64_t>(w.event.duration_s * w.event.rate_hz);
    const uint64_t due = std::min(static_cast<uint64_t>(elapsed_s * w.event.rate_hz) + 1, total);
    for (; w.sent < due; ++w.sent) {
      out->push_back(FloodFrame(w.event, w.sent));
      ++counters.flood_frames;
    }
  }
}

// The speed the motor drives the wheel at: the ramp's, plus white noise while it turns (a
// motor holding zero speed does not wander).
double Plant::Impl::NoisyWheel(const WheelAxis& axis) {
  const double w = axis.ramp_wheel_radps();
  const double sigma = scenario.motors.wheel_speed_noise_radps;
  return w != 0.0 && sigma > 0.0 ? w + sigma * normal(noise_rng) : w;
}

void Plant::Impl::MoveAndEmit(double dt_s, std::vector<can::CanFrame>* out) {
  std::vector<planner::WheelSpeeds> ramp(team.robots.size());
  for (size_t i = 0; i < ramp.size(); ++i) {
    ramp[i] = {NoisyWheel(axes[2 * i]), NoisyWheel(axes[2 * i + 1])};
  }
  if (dt_s > 0.0) sim.Drive(ramp, dt_s);
  std::vector<can::CanFrame> frames;
  for (size_t i = 0; i < ramp.size(); ++i) {
    axes[2 * i].Emit(sim.wheel_speeds()[i].left_radps, dt_s, &frames);
    axes[2 * i + 1].Emit(sim.wheel_speeds()[i].right_radps, dt_s, &frames);
  }
  for (const can::CanFrame& f : frames) {
    if (Drop()) {
      ++counters.frames_dropped_out;
    } else {
      out->push_back(f);
    }
  }
}

std::vector<Pose2> Plant::Impl::Poses() const {
  std::vector<Pose2> poses{sim.payload_W()};
  poses.insert(poses.end(), sim.robots_W().begin(), sim.robots_W().end());
  return poses;
}

void Plant::Impl::CheckObstacles() {
  const std::vector<Pose2> poses = Poses();
  for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
    const Obstacle& obstacle = scenario.obstacles[o];
    for (size_t b = 0; b < poses.size(); ++b) {
      const size_t k = o * poses.size() + b;
      const double d =
          Distance(Position(poses[b]), {obstacle.x_m, obstacle.y_m}) - obstacle.radius_m;
      if (d < clearance[k].first) clearance[k] = {d, static_cast<double>(now_ns) * 1e-9};
      if ((d < 0.0) != (inside[k] != 0)) {
        inside[k] = d < 0.0;
        EventLog::Fields fields = {{"obstacle", std::to_string(o)},
                                   {"body", b == 0 ? "payload" : "robot"}};
        if (b > 0) fields.push_back({"robot", std::to_string(team.robots[b - 1].id)});
        log.Add(now_ns, d < 0.0 ? "obstacle_entered" : "obstacle_left", fields);
      }
    }
  }
}

Plant::Plant(const TeamConfig& team, const PlantScenario& scenario, const PlantOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("Plant: " + error);
  if (scenario.formation_P.size() != team.robots.size()) {
    throw std::invalid_argument(
        "Plant: scenario has " + std::to_string(scenario.formation_P.size()) +
        " formation offsets for " + std::to_string(team.robots.size()) + " robots");
  }
  for (const PlantEvent& e : scenario.events) {
    const bool named = e.type == PlantEventType::kControllerSilent ||
                       e.type == PlantEventType::kControllerError ||
                       e.type == PlantEventType::kRobotRemoved;
    if (named && team.FindRobot(e.robot_id) == nullptr) {
      throw std::invalid_argument("Plant: a " + std::string(PlantEventTypeName(e.type)) +
                                  " event names robot " + std::to_string(e.robot_id) +
                                  ", which is not in the team");
    }
  }
  impl_ = std::make_unique<Impl>(team, scenario, options);
}

Plant::~Plant() = default;

void Plant::HandleFrame(const can::CanFrame& frame) { HandleFrame(frame, impl_->now_ns); }

void Plant::HandleFrame(const can::CanFrame& frame, int64_t heard_ns) {
  ++impl_->counters.frames_heard;
  if (impl_->Drop()) {
    ++impl_->counters.frames_dropped_in;
    return;
  }
  const int64_t t_ns = std::max(heard_ns, impl_->now_ns);
  for (WheelAxis& a : impl_->axes) a.Handle(frame, t_ns, &impl_->log);
}

void Plant::Advance(int64_t t_ns, PlantOutput* out) {
  Impl& p = *impl_;
  if (p.started && t_ns <= p.now_ns) return;
  const double dt_s = p.started ? static_cast<double>(t_ns - p.now_ns) * 1e-9 : 0.0;
  p.started = true;
  p.now_ns = t_ns;
  p.ApplyDueEvents();
  p.Flood(&out->can_frames);
  p.EndWindows();
  for (WheelAxis& a : p.axes) a.Advance(t_ns, &p.log);
  p.MoveAndEmit(dt_s, &out->can_frames);
  p.mocap.Capture(t_ns, p.Poses(), p.Dropouts());
  const size_t before = out->mocap_frames.size();
  p.mocap.PopDue(t_ns, &out->mocap_frames);
  p.counters.mocap_frames += out->mocap_frames.size() - before;
  p.counters.mocap_frames_dropped = p.mocap.dropped();
  p.CheckObstacles();
}

PlantTruth Plant::Truth() const {
  return {static_cast<double>(impl_->now_ns) * 1e-9, impl_->sim.payload_W(), impl_->sim.robots_W(),
          impl_->sim.wheel_speeds()};
}

std::vector<SimEvent> Plant::TakeLog() {
  std::vector<SimEvent> events;
  events.swap(impl_->log.events);
  return events;
}

PlantCounters Plant::counters() const { return impl_->counters; }

std::string Plant::ObstacleReport() const {
  const Impl& p = *impl_;
  std::string report;
  const size_t bodies = p.team.robots.size() + 1;
  for (size_t o = 0; o < p.scenario.obstacles.size(); ++o) {
    const Obstacle& obstacle = p.scenario.obstacles[o];
    report +=
        "obstacle " + std::to_string(o) +
        Format(" (%g, %g, radius %g m): closest", obstacle.x_m, obstacle.y_m, obstacle.radius_m);
    for (size_t b = 0; b < bodies; ++b) {
      const auto& c = p.clearance[o * bodies + b];
      report += b == 0 ? " payload" : ", robot " + std::to_string(p.team.robots[b - 1].id);
      report += Format(" %.3f m at %.2f s", c.first, c.second);
    }
    report += "\n";
  }
  return report;
}

mocap::ModelDef Plant::model_def() const {
  mocap::ModelDef m;
  m.rigid_bodies.push_back({impl_->team.payload_mocap_body, 1, -1, {}});
  for (size_t i = 0; i < impl_->team.robots.size(); ++i) {
    m.rigid_bodies.push_back(
        {impl_->team.robots[i].mocap_body, static_cast<int32_t>(i + 2), -1, {}});
  }
  return m;
}

mocap::NatNetVersion Plant::natnet_version() const {
  return mocap::ParseNatNetVersion(impl_->scenario.mocap.natnet_version);
}

const can::odrive::AxisSim& Plant::axis(size_t robot, WheelSide side) const {
  return impl_->axes.at(2 * robot + static_cast<size_t>(side)).sim();
}

std::string TruthCsvHeader(const TeamConfig& team) {
  std::string h = "t_s,payload_x_m,payload_y_m,payload_yaw_rad";
  for (const RobotConfig& r : team.robots) {
    const std::string p = ",r" + std::to_string(r.id) + "_";
    h += p + "x_m" + p + "y_m" + p + "yaw_rad" + p + "left_radps" + p + "right_radps";
  }
  return h;
}

std::string TruthCsvRow(const PlantTruth& truth) {
  std::string row =
      Format("%.3f", truth.t_s) +
      Format(",%.6f,%.6f,%.6f", truth.payload_W.x_m, truth.payload_W.y_m, truth.payload_W.yaw_rad);
  for (size_t i = 0; i < truth.robots_W.size(); ++i) {
    const Pose2& X = truth.robots_W[i];
    row += Format(",%.6f,%.6f,%.6f", X.x_m, X.y_m, X.yaw_rad);
    row +=
        Format(",%.4f,%.4f", truth.wheels_radps[i].left_radps, truth.wheels_radps[i].right_radps);
  }
  return row;
}

}  // namespace haul::sim
