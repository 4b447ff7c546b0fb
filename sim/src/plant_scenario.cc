#include "haul/sim/plant_scenario.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "haul/common/yaml_config.h"
#include "haul/mocap_bridge/natnet.h"
#include "haul/mocap_bridge/sources.h"
#include "haul/planner/checks.h"
#include "haul/robot_agent/odrive_can_simple.h"

namespace haul::sim {
namespace {

constexpr planner::NamedValue<PlantEventType> kEventTypes[] = {
    {PlantEventType::kPush, "push"},
    {PlantEventType::kControllerSilent, "controller_silent"},
    {PlantEventType::kControllerError, "controller_error"},
    {PlantEventType::kMocapDropout, "mocap_dropout"},
    {PlantEventType::kCanFlood, "can_flood"},
    {PlantEventType::kCanDrop, "can_drop"},
    {PlantEventType::kRobotRemoved, "robot_removed"},
};
constexpr planner::NamedValue<WheelSide> kSides[] = {{WheelSide::kLeft, "left"},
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

double ReadFraction(const YamlNode& parent, const char* key, double fallback, bool allow_one) {
  const auto child = parent.OptionalChild(key);
  if (!child) return fallback;
  const double v = child->AsNonNegativeNumber();
  if (v > 1.0 || (!allow_one && v == 1.0)) {
    child->Fail(std::string("expected a number in [0, 1") + (allow_one ? "]" : ")") + ", got " +
                child->Describe());
  }
  return v;
}

std::vector<Vec2> ReadFormation(const YamlNode& root, const TeamConfig& team) {
  std::vector<Vec2> formation;
  if (const auto list = root.OptionalChild("formation")) {
    for (const YamlNode& r : list->Elements()) {
      r.ExpectKeys({"x_m", "y_m"});
      formation.push_back({r.Bounded("x_m", bounds::kOffsetM), r.Bounded("y_m", bounds::kOffsetM)});
    }
    if (formation.size() != team.robots.size()) {
      list->Fail("expected " + std::to_string(team.robots.size()) + " offsets (one per robot of " +
                 team.source + "), got " + std::to_string(formation.size()));
    }
    return formation;
  }
  for (const RobotConfig& r : team.robots) {
    if (!r.formation_m) {
      root.Fail("formation: required because " + team.source + " has formation auto for robot " +
                std::to_string(r.id));
    }
    formation.push_back(*r.formation_m);
  }
  return formation;
}

std::vector<double> ReadStartYaws(const YamlNode& root, size_t robots, double fallback) {
  const auto node = root.OptionalChild("robot_start_yaw_rad");
  if (!node) return std::vector<double>(robots, fallback);
  if (node->IsScalar()) return std::vector<double>(robots, node->AsBounded(bounds::kAngleRad));
  node->AsNumbers(robots);  // shape first
  std::vector<double> yaws;
  for (const YamlNode& e : node->Elements()) yaws.push_back(e.AsBounded(bounds::kAngleRad));
  return yaws;
}

std::vector<Obstacle> ReadObstacles(const YamlNode& root, const TeamConfig& team) {
  const auto list = root.OptionalChild("obstacles");
  if (!list) return team.obstacles;
  std::vector<Obstacle> obstacles;
  if (list->IsNull()) return obstacles;
  for (const YamlNode& o : list->Elements()) {
    o.ExpectKeys({"x_m", "y_m", "radius_m"});
    obstacles.push_back({o.Bounded("x_m", bounds::kPositionM), o.Bounded("y_m", bounds::kPositionM),
                         o.BoundedOr("radius_m", bounds::kRadiusM, 0.0)});
  }
  return obstacles;
}

PlantMocapOptions ReadMocap(const YamlNode& root) {
  PlantMocapOptions m;
  const auto node = root.OptionalChild("mocap");
  if (!node) return m;
  node->ExpectKeys({"rate_hz", "position_noise_m", "yaw_noise_rad", "latency_s",
                    "dropout_probability", "up_axis", "natnet_version", "payload_height_m",
                    "robot_height_m"});
  m.rate_hz = node->BoundedOr("rate_hz", bounds::kMocapRateHz, m.rate_hz);
  m.position_noise_m = node->BoundedOr("position_noise_m", bounds::kNoiseM, m.position_noise_m);
  m.yaw_noise_rad = node->BoundedOr("yaw_noise_rad", bounds::kNoiseRad, m.yaw_noise_rad);
  m.latency_s = node->BoundedOr("latency_s", bounds::kLatencyS, m.latency_s);
  m.dropout_probability = ReadFraction(*node, "dropout_probability", 0.0, false);
  m.payload_height_m = node->BoundedOr("payload_height_m", bounds::kHeightM, m.payload_height_m);
  m.robot_height_m = node->BoundedOr("robot_height_m", bounds::kHeightM, m.robot_height_m);
  if (const auto up = node->OptionalChild("up_axis")) {
    const std::string text = up->AsString();
    if (text != "y" && text != "z") up->Fail("expected y or z, got " + up->Describe());
    m.up_axis = text == "y" ? MocapUpAxis::kY : MocapUpAxis::kZ;
  }
  if (const auto v = node->OptionalChild("natnet_version")) {
    const auto version = ParseNamed(*v, mocap::ParseNatNetVersion);
    if (!mocap::IsSupported(version))
      v->Fail("expected a version in 3.0..4.x, got " + v->Describe());
    m.natnet_version = v->AsString();
  }
  return m;
}

PlantMotorOptions ReadMotors(const YamlNode& root) {
  PlantMotorOptions m;
  const auto node = root.OptionalChild("motors");
  if (!node) return m;
  node->ExpectKeys({"lag_s", "wheel_speed_noise_radps", "slip_fraction", "vel_ramp_rev_s2",
                    "watchdog_timeout_s", "heartbeat_period_s", "encoder_period_s"});
  m.lag_s = node->BoundedOr("lag_s", bounds::kShortTimeS, m.lag_s);
  m.wheel_speed_noise_radps =
      node->BoundedOr("wheel_speed_noise_radps", bounds::kNoiseRadps, m.wheel_speed_noise_radps);
  m.slip_fraction = ReadFraction(*node, "slip_fraction", m.slip_fraction, false);
  m.vel_ramp_rev_s2 = node->BoundedOr("vel_ramp_rev_s2", bounds::kVelRampRevS2, m.vel_ramp_rev_s2);
  m.watchdog_timeout_s =
      node->BoundedOr("watchdog_timeout_s", bounds::kShortTimeS, m.watchdog_timeout_s);
  m.heartbeat_period_s =
      node->BoundedOr("heartbeat_period_s", bounds::kPeriodS, m.heartbeat_period_s);
  m.encoder_period_s = node->BoundedOr("encoder_period_s", bounds::kPeriodS, m.encoder_period_s);
  return m;
}

void ReadRobot(const YamlNode& e, const TeamConfig& team, PlantEvent* event) {
  const YamlNode robot = e.Child("robot");
  const int64_t id = robot.AsInteger();
  if (id < 1 || !team.FindRobot(static_cast<uint32_t>(id))) {
    robot.Fail("no robot " + robot.Describe() + " in " + team.source);
  }
  event->robot_id = static_cast<uint32_t>(id);
}

void ReadController(const YamlNode& e, const TeamConfig& team, PlantEvent* event) {
  ReadRobot(e, team, event);
  event->side = ParseNamed(e.Child("side"), WheelSideFromName);
}

uint32_t ReadFloodId(const YamlNode& e, const TeamConfig& team) {
  const auto node = e.OptionalChild("can_id");
  if (!node) return 0x7FF;
  const int64_t id = node->AsInteger();
  if (id < 0 || id > 0x7FF) node->Fail("expected an 11-bit id 0..2047, got " + node->Describe());
  const uint32_t node_id = can::odrive::NodeOf(static_cast<uint32_t>(id));
  for (const RobotConfig& r : team.robots) {
    if (r.can.left_node_id == node_id || r.can.right_node_id == node_id) {
      node->Fail("id " + node->Describe() + " belongs to robot " + std::to_string(r.id) +
                 "'s controller (node " + std::to_string(node_id) + "); a flood must be foreign");
    }
  }
  return static_cast<uint32_t>(id);
}

// The keys each event type takes besides time_s and type.
void ReadEventFields(const YamlNode& e, const TeamConfig& team, PlantEvent* ev) {
  switch (ev->type) {
    case PlantEventType::kPush:
      e.ExpectKeys({"time_s", "type", "dx_m", "dy_m"});
      ev->push_W = {e.BoundedOr("dx_m", bounds::kOffsetM, 0.0),
                    e.BoundedOr("dy_m", bounds::kOffsetM, 0.0)};
      break;
    case PlantEventType::kControllerSilent:
      e.ExpectKeys({"time_s", "type", "robot", "side", "duration_s"});
      ReadController(e, team, ev);
      ev->duration_s = e.BoundedOr("duration_s", bounds::kEventTimeS, 0.0);
      break;
    case PlantEventType::kControllerError: {
      e.ExpectKeys({"time_s", "type", "robot", "side", "axis_error"});
      ReadController(e, team, ev);
      const YamlNode bits = e.Child("axis_error");
      const int64_t v = bits.AsInteger();
      if (v < 1 || v > 0xFFFFFFFFll) bits.Fail("expected 1..4294967295, got " + bits.Describe());
      ev->axis_error = static_cast<uint32_t>(v);
      break;
    }
    case PlantEventType::kMocapDropout:
      e.ExpectKeys({"time_s", "type", "duration_s"});
      ev->duration_s = e.Bounded("duration_s", bounds::kDurationS);
      break;
    case PlantEventType::kCanFlood:
      e.ExpectKeys({"time_s", "type", "rate_hz", "duration_s", "can_id"});
      ev->rate_hz = e.Bounded("rate_hz", bounds::kFloodRateHz);
      ev->duration_s = e.Bounded("duration_s", bounds::kDurationS);
      ev->can_id = ReadFloodId(e, team);
      break;
    case PlantEventType::kCanDrop:
      e.ExpectKeys({"time_s", "type", "fraction", "duration_s"});
      if (!e.Has("fraction")) e.Child("fraction");  // "missing required key"
      ev->fraction = ReadFraction(e, "fraction", 0.0, true);
      ev->duration_s = e.Bounded("duration_s", bounds::kDurationS);
      break;
    case PlantEventType::kRobotRemoved:
      e.ExpectKeys({"time_s", "type", "robot"});
      ReadRobot(e, team, ev);
      break;
  }
}

std::vector<PlantEvent> ReadEvents(const YamlNode& root, const TeamConfig& team) {
  std::vector<PlantEvent> events;
  const auto list = root.OptionalChild("events");
  if (!list || list->IsNull()) return events;
  for (const YamlNode& e : list->Elements()) {
    e.ExpectMap();
    PlantEvent ev;
    ev.time_s = e.Bounded("time_s", bounds::kEventTimeS);
    ev.type = ParseNamed(e.Child("type"), PlantEventTypeFromName);
    ReadEventFields(e, team, &ev);
    events.push_back(ev);
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const PlantEvent& a, const PlantEvent& b) { return a.time_s < b.time_s; });
  return events;
}

PlantScenario Read(const YamlNode& root, const TeamConfig& team) {
  root.ExpectKeys({"description", "start", "formation", "robot_start_yaw_rad", "obstacles", "mocap",
                   "motors", "events", "tick_s"});
  PlantScenario s;
  s.source = root.source();
  const std::vector<double> start = root.Child("start").AsBoundedNumbers(
      {bounds::kPositionM, bounds::kPositionM, bounds::kAngleRad});
  s.start_W = {start[0], start[1], start[2]};
  s.formation_P = ReadFormation(root, team);
  s.robot_start_yaw_rad = ReadStartYaws(root, team.robots.size(), s.start_W.yaw_rad);
  s.obstacles = ReadObstacles(root, team);
  s.mocap = ReadMocap(root);
  s.motors = ReadMotors(root);
  s.events = ReadEvents(root, team);
  if (const auto tick = root.OptionalChild("tick_s")) {
    const double v = tick->AsNumber();
    if (!(v >= 0.0005 && v <= 0.01)) {
      tick->Fail("expected a tick in 0.0005..0.01 s, got " + tick->Describe());
    }
    s.tick_s = v;
  }
  return s;
}

}  // namespace

std::string_view PlantEventTypeName(PlantEventType type) {
  return planner::NameOf(kEventTypes, type);
}
PlantEventType PlantEventTypeFromName(std::string_view name) {
  return planner::ValueOf(kEventTypes, name, "event type");
}
std::string_view WheelSideName(WheelSide side) { return planner::NameOf(kSides, side); }
WheelSide WheelSideFromName(std::string_view name) {
  return planner::ValueOf(kSides, name, "wheel side");
}

PlantScenario LoadPlantScenario(const std::string& file_path, const TeamConfig& team) {
  return Read(YamlNode::LoadFile(file_path), team);
}

PlantScenario ParsePlantScenario(const std::string& yaml_text, const std::string& source_name,
                                 const TeamConfig& team) {
  return Read(YamlNode::LoadString(yaml_text, source_name), team);
}

}  // namespace haul::sim
