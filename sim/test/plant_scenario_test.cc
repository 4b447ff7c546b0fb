// The plant simulator's scenario file: keys, defaults, and errors that name the field.
#include "haul/sim/plant_scenario.h"

#include <gtest/gtest.h>

#include <string>

#include "haul/common/yaml_config.h"
#include "plant_test_team.h"

namespace haul::sim {
namespace {

std::string ErrorOf(const std::string& yaml, const TeamConfig& team = TwoRobots()) {
  try {
    ParsePlantScenario(yaml, "s.yaml", team);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlantScenario, NamesRoundTrip) {
  for (const auto type :
       {PlantEventType::kPush, PlantEventType::kControllerSilent, PlantEventType::kControllerError,
        PlantEventType::kMocapDropout, PlantEventType::kCanFlood, PlantEventType::kCanDrop,
        PlantEventType::kRobotRemoved}) {
    EXPECT_EQ(PlantEventTypeFromName(PlantEventTypeName(type)), type);
  }
  for (const auto side : {WheelSide::kLeft, WheelSide::kRight}) {
    EXPECT_EQ(WheelSideFromName(WheelSideName(side)), side);
  }
}

TEST(PlantScenario, DefaultsComeFromTheTeamConfig) {
  const PlantScenario s = ParsePlantScenario("start: [0.5, -0.2, 0.3]\n", "s.yaml", TwoRobots());
  EXPECT_DOUBLE_EQ(s.start_W.x_m, 0.5);
  ASSERT_EQ(s.formation_P.size(), 2u);
  EXPECT_DOUBLE_EQ(s.formation_P[1].x_m, -1.0);
  ASSERT_EQ(s.robot_start_yaw_rad.size(), 2u);
  EXPECT_DOUBLE_EQ(s.robot_start_yaw_rad[1], 0.3);  // the payload's yaw
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius_m, 0.1);
  EXPECT_DOUBLE_EQ(s.mocap.rate_hz, 120.0);
  EXPECT_EQ(s.mocap.up_axis, MocapUpAxis::kY);
  EXPECT_DOUBLE_EQ(s.motors.watchdog_timeout_s, 0.5);
  EXPECT_TRUE(s.events.empty());
}

TEST(PlantScenario, ReadsEveryKeyAndSortsEvents) {
  const PlantScenario s = ParsePlantScenario(
      "start: [0, 0, 0]\n"
      "formation: [{x_m: 1.1, y_m: 0.5}, {x_m: -0.9, y_m: 0.5}]\n"
      "robot_start_yaw_rad: [0.1, -0.1]\n"
      "obstacles: []\n"
      "mocap: {rate_hz: 240, position_noise_m: 0.001, yaw_noise_rad: 0.002, latency_s: 0.004,\n"
      "        dropout_probability: 0.01, up_axis: z, natnet_version: '3.1'}\n"
      "motors: {lag_s: 0.05, wheel_speed_noise_radps: 0.1, slip_fraction: 0.02,\n"
      "         vel_ramp_rev_s2: 20, watchdog_timeout_s: 0.3}\n"
      "events:\n"
      "  - {time_s: 9, type: can_drop, fraction: 0.1, duration_s: 2}\n"
      "  - {time_s: 3, type: push, dx_m: 0, dy_m: 0.4}\n"
      "  - {time_s: 4, type: controller_silent, robot: 7, side: right}\n"
      "  - {time_s: 5, type: controller_error, robot: 1, side: left, axis_error: 256}\n"
      "  - {time_s: 6, type: mocap_dropout, duration_s: 0.5}\n"
      "  - {time_s: 7, type: can_flood, rate_hz: 4000, duration_s: 1}\n",
      "s.yaml", TwoRobots());
  EXPECT_DOUBLE_EQ(s.formation_P[0].x_m, 1.1);
  EXPECT_DOUBLE_EQ(s.robot_start_yaw_rad[1], -0.1);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.mocap.up_axis, MocapUpAxis::kZ);
  EXPECT_EQ(s.mocap.natnet_version, "3.1");
  EXPECT_DOUBLE_EQ(s.motors.slip_fraction, 0.02);
  ASSERT_EQ(s.events.size(), 6u);
  EXPECT_EQ(s.events[0].type, PlantEventType::kPush);
  EXPECT_DOUBLE_EQ(s.events[0].push_W.y_m, 0.4);
  EXPECT_EQ(s.events[1].robot_id, 7u);
  EXPECT_EQ(s.events[1].side, WheelSide::kRight);
  EXPECT_EQ(s.events[2].axis_error, 256u);
  EXPECT_EQ(s.events[4].can_id, 0x7FFu);
  EXPECT_DOUBLE_EQ(s.events[5].fraction, 0.1);
}

TEST(PlantScenario, RejectsBadFilesNamingTheField) {
  EXPECT_EQ(ErrorOf("start: [0, 0, 0]\nspeed: 3\n").rfind("s.yaml: ", 0), 0u);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nspeed: 3\n").find("speed"), std::string::npos);
  EXPECT_NE(ErrorOf("formation: []\n").find("start"), std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nformation: [{x_m: 1, y_m: 0}]\n")
                .find("formation: expected 2 offsets"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nmocap: {latency_s: -1}\n").find("mocap.latency_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nmocap: {rate_hz: 2000}\n")
                .find("mocap.rate_hz: expected 1..1000 Hz, got 2000"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("start: [0, 0, 0]\nmocap: {up_axis: x}\n").find("mocap.up_axis: expected y or z"),
      std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nmotors: {slip_fraction: 1}\n")
                .find("motors.slip_fraction: expected a number in [0, 1), got 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nevents: [{time_s: 1, type: teleport}]\n")
                .find("events[0].type: unknown event type 'teleport'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nevents: [{time_s: 1, type: push, dz_m: 1}]\n").find("dz_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\n"
                    "events: [{time_s: 1, type: controller_silent, robot: 9, side: left}]\n")
                .find("events[0].robot: no robot 9 in team.yaml"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nevents: [{time_s: 1, type: robot_removed, robot: 9}]\n")
                .find("events[0].robot: no robot 9 in team.yaml"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\n"
                    "events: [{time_s: 1, type: robot_removed, robot: 1, side: left}]\n")
                .find("side"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\n"
                    "events: [{time_s: 1, type: controller_silent, robot: 1, side: middle}]\n")
                .find("events[0].side: expected one of left, right, got middle"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\n"
                    "events: [{time_s: 1, type: can_flood, rate_hz: 10, duration_s: 1,"
                    " can_id: 0x41}]\n")
                .find("events[0].can_id: id 0x41 belongs to robot 1's controller (node 2)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\nevents: [{time_s: 1, type: can_drop, duration_s: 1}]\n")
                .find("events[0].fraction"),
            std::string::npos);
}

// Issue 19, D9: a latency of 1e10 s behaved as none; 1e308 for start, noise or push put inf into
// the NatNet output.
TEST(PlantScenario, ExtremeValuesAreRefusedWithUnitAndShortValue) {
  EXPECT_EQ(ErrorOf("start: [0, 0, 0]\nmocap: {latency_s: 1e10}\n"),
            "s.yaml: mocap.latency_s: expected 0..1 s, got 1e+10");
  EXPECT_EQ(ErrorOf("start: [1e308, 0, 0]\n"),
            "s.yaml: start[0]: expected -1000..1000 m, got 1e+308");
  EXPECT_EQ(ErrorOf("start: [0, 0, 0]\nmocap: {position_noise_m: 1e308}\n"),
            "s.yaml: mocap.position_noise_m: expected 0..10 m, got 1e+308");
  EXPECT_EQ(ErrorOf("start: [0, 0, 0]\nevents: [{time_s: 1, type: push, dx_m: 1e308}]\n"),
            "s.yaml: events[0].dx_m: expected -100..100 m, got 1e+308");
  EXPECT_EQ(ErrorOf("start: [0, 0, 0]\nevents: [{time_s: .inf, type: push}]\n"),
            "s.yaml: events[0].time_s: expected 0..86400 s, got inf");
}

TEST(PlantScenario, AutoFormationNeedsTheScenarioFormation) {
  EXPECT_NE(ErrorOf("start: [0, 0, 0]\n", TwoRobots(true))
                .find("formation: required because team.yaml has formation auto for robot 7"),
            std::string::npos);
  const PlantScenario s =
      ParsePlantScenario("start: [0, 0, 0]\nformation: [{x_m: 1, y_m: 0}, {x_m: -1, y_m: 0}]\n",
                         "s.yaml", TwoRobots(true));
  EXPECT_DOUBLE_EQ(s.formation_P[1].x_m, -1.0);
}

}  // namespace
}  // namespace haul::sim
