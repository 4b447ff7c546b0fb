#include "haul/sim/plant_scenario.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "haul/can/odrive_can_simple.h"
#include "haul/common/checks.h"
#include "haul/common/names.h"
#include "haul/common/schema.h"
#include "haul/common/yaml_config.h"
#include "haul/natnet/natnet.h"

namespace haul::sim {
namespace {

constexpr NamedValue<PlantEventType> kEventTypes[] = {
    {PlantEventType::kPush, "push"},
    {PlantEventType::kControllerSilent, "controller_silent"},
    {PlantEventType::kControllerError, "controller_error"},
    {PlantEventType::kMocapDropout, "mocap_dropout"},
    {PlantEventType::kCanFlood, "can_flood"},
    {PlantEventType::kCanDrop, "can_drop"},
    {PlantEventType::kRobotRemoved, "robot_removed"},
};
constexpr NamedValue<WheelSide> kSides[] = {{WheelSide::kLeft, "left"},
                                                     {WheelSide::kRight, "right"}};

// Runs `parse` on the node's string and turns its std::invalid_argument into the node's error.
template <typename Parse>
auto ParseNamed(const YamlNode& node, Parse parse) {
  const std::string text = node.AsString();
  try {
    return parse(text);
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
}

// A fraction in [0, 1] (`allow_one`) or [0, 1).
template <class T>
typename Schema<T>::Reader Fraction(double T::*m, bool allow_one) {
  return [m, allow_one](const YamlNode& n, T* t) {
    const double v = n.AsNonNegativeNumber();
    if (v > 1.0 || (!allow_one && v == 1.0)) {
      n.Fail(std::string("expected a number in [0, 1") + (allow_one ? "]" : ")") + ", got " +
             n.Describe());
    }
    t->*m = v;
  };
}

void ReadUpAxis(const YamlNode& n, PlantMocapOptions* m) {
  const std::string text = n.AsString();
  if (text != "y" && text != "z") n.Fail("expected y or z, got " + n.Describe());
  m->up_axis = text == "y" ? MocapUpAxis::kY : MocapUpAxis::kZ;
}

void ReadNatNetVersion(const YamlNode& n, PlantMocapOptions* m) {
  const auto version = ParseNamed(n, mocap::ParseNatNetVersion);
  if (!mocap::IsSupported(version)) n.Fail("expected a version in 3.0..4.x, got " + n.Describe());
  m->natnet_version = n.AsString();
}

Schema<PlantMocapOptions> MocapSchema() {
  using M = PlantMocapOptions;
  Schema<M> s;
  s.Number("rate_hz", &M::rate_hz, bounds::kMocapRateHz, "frame rate")
      .Number("position_noise_m", &M::position_noise_m, bounds::kNoiseM,
              "std. dev. of the noise on x and y (W) per body and frame; also sent as the mean "
              "marker error")
      .Number("yaw_noise_rad", &M::yaw_noise_rad, bounds::kNoiseRad, "std. dev. of the heading noise")
      .Number("latency_s", &M::latency_s, bounds::kLatencyS,
              "capture to send; reported in the camera timestamps")
      .Custom("dropout_probability", Fraction<M>(&M::dropout_probability, false), "number",
              "[0, 1)", "0", "each frame lost on its own with this probability")
      .Custom("up_axis", ReadUpAxis, "one of", "y, z", "y", "`y` (Motive's default) or `z`: the axis streamed as up")
      .Custom("natnet_version", ReadNatNetVersion, "text", "3.0..4.x", M{}.natnet_version,
              "frame layout (3.x and 4.1+ layouts)")
      .Number("payload_height_m", &M::payload_height_m, bounds::kHeightM,
              "payload body height (the up coordinate)")
      .Number("robot_height_m", &M::robot_height_m, bounds::kHeightM,
              "robot body height (the up coordinate)");
  return s;
}

Schema<PlantMotorOptions> MotorSchema() {
  using M = PlantMotorOptions;
  Schema<M> s;
  s.Number("lag_s", &M::lag_s, bounds::kShortTimeS, "first-order lag of the wheel behind the ramp")
      .Number("wheel_speed_noise_radps", &M::wheel_speed_noise_radps, bounds::kNoiseRadps,
              "wheel-speed noise, per tick while driven")
      .Custom("slip_fraction", Fraction<M>(&M::slip_fraction, false), "number", "[0, 1)", "0",
              "share of the rim speed lost on the ground")
      .Number("vel_ramp_rev_s2", &M::vel_ramp_rev_s2, bounds::kVelRampRevS2,
              "ODrive vel_ramp_rate (motor turns/s^2); 0: no ramp")
      .Number("watchdog_timeout_s", &M::watchdog_timeout_s, bounds::kShortTimeS,
              "axis watchdog; 0 disables it")
      .Number("heartbeat_period_s", &M::heartbeat_period_s, bounds::kPeriodS, "cyclic Heartbeat period")
      .Number("encoder_period_s", &M::encoder_period_s, bounds::kPeriodS,
              "cyclic Get_Encoder_Estimates period");
  return s;
}

// A robot id of the team, into the event.
Schema<PlantEvent>::Reader TeamRobot(const TeamConfig& team) {
  return [&team](const YamlNode& n, PlantEvent* e) {
    const int64_t id = n.AsInteger();
    if (id < 1 || !team.FindRobot(static_cast<uint32_t>(id))) {
      n.Fail("no robot " + n.Describe() + " in " + team.source);
    }
    e->robot_id = static_cast<uint32_t>(id);
  };
}

// An 11-bit id that is no controller's of the team.
Schema<PlantEvent>::Reader ForeignCanId(const TeamConfig& team) {
  return [&team](const YamlNode& n, PlantEvent* e) {
    const int64_t id = n.AsInteger();
    if (id < 0 || id > 0x7FF) n.Fail("expected an 11-bit id 0..2047, got " + n.Describe());
    const uint32_t node_id = can::odrive::NodeOf(static_cast<uint32_t>(id));
    for (const RobotConfig& r : team.robots) {
      if (r.can.left_node_id == node_id || r.can.right_node_id == node_id) {
        n.Fail("id " + n.Describe() + " belongs to robot " + std::to_string(r.id) +
               "'s controller (node " + std::to_string(node_id) + "); a flood must be foreign");
      }
    }
    e->can_id = static_cast<uint32_t>(id);
  };
}

constexpr Bound kAxisError{1, 4294967295.0, "(ODrive axis error bits)"};

// The keys every event has; `type` is read before the schema of its type is chosen.
Schema<PlantEvent> EventBase() {
  Schema<PlantEvent> s;
  s.Number("time_s", &PlantEvent::time_s, bounds::kEventTimeS, "when it happens",
           Need::kRequired)
      .Enum("type", &PlantEvent::type, kEventTypes, "what happens", Need::kRequired);
  return s;
}

// The keys of each event type.
Schema<PlantEvent> EventSchema(PlantEventType type, const TeamConfig& team) {
  using E = PlantEvent;
  Schema<E> s = EventBase();
  const bool controller =
      type == PlantEventType::kControllerSilent || type == PlantEventType::kControllerError;
  if (type == PlantEventType::kPush) {
    s.Number("dx_m", [](E& e) -> double& { return e.push_W.x_m; }, bounds::kOffsetM, "push: shift")
        .Number("dy_m", [](E& e) -> double& { return e.push_W.y_m; }, bounds::kOffsetM, "push: shift");
  }
  if (controller || type == PlantEventType::kRobotRemoved) {
    s.Custom("robot", TeamRobot(team), "integer", "a robot id of the team", "", "the robot",
             Need::kRequired);
  }
  if (controller) s.Enum("side", &E::side, kSides, "which controller", Need::kRequired);
  if (type == PlantEventType::kControllerError) {
    s.Integer("axis_error", &E::axis_error, kAxisError, "the error it reports", Need::kRequired);
  }
  const bool timed = type == PlantEventType::kMocapDropout || type == PlantEventType::kCanFlood ||
                     type == PlantEventType::kCanDrop;
  if (type == PlantEventType::kControllerSilent) {
    s.Number("duration_s", &E::duration_s, bounds::kEventTimeS, "0: for good");
  }
  if (type == PlantEventType::kCanFlood) {
    s.Number("rate_hz", &E::rate_hz, bounds::kFloodRateHz, "frames per second", Need::kRequired);
  }
  if (type == PlantEventType::kCanDrop) {
    s.Custom("fraction", Fraction<E>(&E::fraction, true), "number", "[0, 1]", "",
             "share of frames lost", Need::kRequired);
  }
  if (timed) s.Number("duration_s", &E::duration_s, bounds::kDurationS, "how long", Need::kRequired);
  if (type == PlantEventType::kCanFlood) {
    s.Custom("can_id", ForeignCanId(team), "integer", "0..2047, no controller's", "2047",
             "the flood's 11-bit id");
    s.Integer("error_every", &E::error_every, bounds::kFloodErrorEvery,
              "every Nth flood frame is a CAN error frame (controller problem: TX error\n"
              "warning, as a saturated bus raises); 0: none");
  }
  return s;
}

void ReadEvents(const YamlNode& n, const TeamConfig& team, PlantScenario* s) {
  if (n.IsNull()) return;
  for (const YamlNode& e : n.Elements()) {
    e.ExpectMap();
    const PlantEventType type = ParseNamed(e.Child("type"), PlantEventTypeFromName);
    s->events.push_back(EventSchema(type, team).Read(e));
  }
  std::stable_sort(s->events.begin(), s->events.end(),
                   [](const PlantEvent& a, const PlantEvent& b) { return a.time_s < b.time_s; });
}

void ReadFormation(const YamlNode& n, const TeamConfig& team, PlantScenario* s) {
  for (const YamlNode& r : n.Elements()) s->formation_P.push_back(OffsetSchema().Read(r));
  if (s->formation_P.size() != team.robots.size()) {
    n.Fail("expected " + std::to_string(team.robots.size()) + " offsets (one per robot of " +
           team.source + "), got " + std::to_string(s->formation_P.size()));
  }
}

void ReadStartYaws(const YamlNode& n, size_t robots, PlantScenario* s) {
  s->robot_start_yaw_rad.clear();
  if (n.IsScalar()) {
    s->robot_start_yaw_rad.assign(robots, n.AsBounded(bounds::kAngleRad));
    return;
  }
  n.AsNumbers(robots);  // shape first
  for (const YamlNode& e : n.Elements()) s->robot_start_yaw_rad.push_back(e.AsBounded(bounds::kAngleRad));
}

void ReadTick(const YamlNode& n, PlantScenario* s) {
  const double v = n.AsNumber();
  if (!(v >= 0.0005 && v <= 0.01)) n.Fail("expected a tick in 0.0005..0.01 s, got " + n.Describe());
  s->tick_s = v;
}

void ReadObstacles(const YamlNode& n, PlantScenario* s) {
  s->obstacles.clear();  // given: these, not the team file's
  if (n.IsNull()) return;
  for (const YamlNode& o : n.Elements()) s->obstacles.push_back(ObstacleSchema().Read(o));
}

Schema<PlantScenario> PlantSchema(const TeamConfig& team) {
  using P = PlantScenario;
  Schema<P> s;
  s.Custom("description", [](const YamlNode& n, P*) { n.AsString(); }, "text", "", "",
           "free text")
      .Custom("start", [](const YamlNode& n, P* p) {
        const std::vector<double> v =
            n.AsBoundedNumbers({bounds::kPositionM, bounds::kPositionM, bounds::kAngleRad});
        p->start_W = {v[0], v[1], v[2]};
      }, "pose", "[x_m, y_m, yaw_rad]", "", "payload centroid at time 0, world frame W", Need::kRequired)
      .Custom("formation", [&team](const YamlNode& n, P* p) { ReadFormation(n, team, p); }, "list",
              "{x_m, y_m} per robot", "the team file's", "true robot offsets in the payload frame, one per robot in config order; required "
              "when the config says `auto`")
      .Custom("robot_start_yaw_rad", [&team](const YamlNode& n, P* p) {
        ReadStartYaws(n, team.robots.size(), p);
      }, "number or list", DescribeBound(bounds::kAngleRad), "the payload yaw",
              "one number for every robot, or a list with one per robot")
      .Custom("obstacles", ReadObstacles, "list", "{x_m, y_m, radius_m}", "the team file's",
              "physical obstacles, for reporting: `obstacle_entered` / `obstacle_left` lines when "
              "the payload centroid or a robot centre crosses an edge, and closest approaches at "
              "exit; `[]` for none")
      .Section("mocap", &P::mocap, MocapSchema(), "the simulated mocap system")
      .Section("motors", &P::motors, MotorSchema(), "the simulated ODrive axes")
      .Custom("events", [&team](const YamlNode& n, P* p) { ReadEvents(n, team, p); }, "list",
              KnownNames(kEventTypes), "", "scheduled events (below), each applied at the first tick at or after its `time_s`")
      .Custom("tick_s", ReadTick, "number", "0.0005..0.01 s", "0.001", "the real-time tick: mocap and cyclic CAN frames go out on the first tick at or "
              "after they are due; coarser ticks cost fewer system calls");
  return s;
}

PlantScenario Read(const YamlNode& root, const TeamConfig& team) {
  PlantScenario s;
  s.source = root.source();
  s.obstacles = team.obstacles;
  PlantSchema(team).ReadInto(root, &s);
  if (!root.Has("formation")) {
    for (const RobotConfig& r : team.robots) {
      if (!r.formation_m) {
        root.Fail("formation: required because " + team.source +
                  " has formation auto for robot " + std::to_string(r.id));
      }
      s.formation_P.push_back(*r.formation_m);
    }
  }
  if (!root.Has("robot_start_yaw_rad")) {
    s.robot_start_yaw_rad.assign(team.robots.size(), s.start_W.yaw_rad);
  }
  return s;
}

}  // namespace

std::string_view PlantEventTypeName(PlantEventType type) {
  return NameOf(kEventTypes, type);
}
PlantEventType PlantEventTypeFromName(std::string_view name) {
  return ValueOf(kEventTypes, name, "event type");
}
std::string_view WheelSideName(WheelSide side) { return NameOf(kSides, side); }
WheelSide WheelSideFromName(std::string_view name) {
  return ValueOf(kSides, name, "wheel side");
}

PlantScenario LoadPlantScenario(const std::string& file_path, const TeamConfig& team) {
  return Read(YamlNode::LoadFile(file_path), team);
}

std::vector<FieldDoc> PlantScenarioFields(const TeamConfig& team) {
  std::vector<FieldDoc> rows = PlantSchema(team).Document();
  for (const NamedValue<PlantEventType>& t : kEventTypes) {
    EventSchema(t.value, team).Document("events[" + std::string(t.name) + "].", &rows);
  }
  return rows;
}

PlantScenario ParsePlantScenario(const std::string& yaml_text, const std::string& source_name,
                                 const TeamConfig& team) {
  return Read(YamlNode::LoadString(yaml_text, source_name), team);
}

}  // namespace haul::sim
