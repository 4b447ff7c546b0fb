#pragma once
// The plant simulator's scenario file (format: sim/scenarios/README.md): where the team starts,
// the physical obstacles, how the mocap system and the motors behave, and the scheduled events.
// It is read against the team config, which says which robots and controllers exist.
//
// Loading rejects unknown keys and names the file, the key path and the value in every error:
//   demo.yaml: events[1].side: expected one of left, right, got middle
// Times are seconds of simulated time; time 0 is when the simulator starts.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "haul/common/se2.h"
#include "haul/common/team_config.h"

namespace haul::sim {

enum class PlantEventType {
  kPush,              // payload and robots shifted by (dx_m, dy_m) in W
  kControllerSilent,  // one motor controller leaves the bus (sends and hears nothing)
  kControllerError,   // one motor controller latches `axis_error` and drops to IDLE
  kMocapDropout,      // no NatNet frame is sent for duration_s
  kCanFlood,          // foreign frames at rate_hz for duration_s
  kCanDrop,           // each of the sim's frames (both ways) lost with `fraction` for duration_s
  kRobotRemoved,      // one robot is taken out from under the payload: the others carry it
};
// "push", "controller_silent", ...; FromName throws std::invalid_argument listing the names.
std::string_view PlantEventTypeName(PlantEventType type);
PlantEventType PlantEventTypeFromName(std::string_view name);

enum class WheelSide { kLeft = 0, kRight = 1 };
std::string_view WheelSideName(WheelSide side);  // "left", "right"
WheelSide WheelSideFromName(std::string_view name);

enum class MocapUpAxis { kY, kZ };  // the axis the simulated Motive streams as up

struct PlantEvent {
  double time_s = 0.0;
  PlantEventType type = PlantEventType::kPush;
  Vec2 push_W;            // push
  uint32_t robot_id = 0;  // controller_silent, controller_error, robot_removed
  WheelSide side = WheelSide::kLeft;
  uint32_t axis_error = 0;  // controller_error: ODrive axis error bits, non-zero
  // mocap_dropout, can_flood, can_drop: how long; controller_silent: 0 = for good.
  double duration_s = 0.0;
  double rate_hz = 0.0;     // can_flood: frames per second
  uint32_t can_id = 0x7FF;  // can_flood: 11-bit id, of no controller of the team
  uint32_t error_every = 0; // can_flood: every Nth frame is an error frame instead (0: none)
  double fraction = 0.0;    // can_drop: 0..1
};

struct PlantMocapOptions {
  double rate_hz = 120.0;
  double position_noise_m = 0.0;     // std. dev. per axis of the ground plane, per frame
  double yaw_noise_rad = 0.0;        // std. dev. per frame
  double latency_s = 0.0;            // capture to send; reported in the camera timestamps
  double dropout_probability = 0.0;  // each frame lost on its own with this probability
  MocapUpAxis up_axis = MocapUpAxis::kY;
  std::string natnet_version = "4.1";  // layout of the frames: 3.0 .. 4.x
  double payload_height_m = 0.25;      // height of the rigid bodies above the floor
  double robot_height_m = 0.10;
};

struct PlantMotorOptions {
  double lag_s = 0.0;                    // first-order lag of the wheel behind the ramp
  double wheel_speed_noise_radps = 0.0;  // white noise on the driven wheel speed, per 2 ms step
  double slip_fraction = 0.0;            // share of the rim speed lost on the ground, [0, 1)
  double vel_ramp_rev_s2 = 50.0;         // ODrive vel_ramp_rate (motor turns/s^2); 0: no ramp
  double watchdog_timeout_s = 0.5;       // ODrive axis watchdog; 0: disabled
  double heartbeat_period_s = 0.1;       // cyclic Heartbeat
  double encoder_period_s = 0.01;        // cyclic Get_Encoder_Estimates
};

struct PlantScenario {
  std::string source;  // file name, for messages
  Pose2 start_W;       // payload centroid at time 0
  // Per robot, in team config order: true offset in the payload frame and start heading.
  std::vector<Vec2> formation_P;
  std::vector<double> robot_start_yaw_rad;
  std::vector<Obstacle> obstacles;  // physical; default: the team config's
  PlantMocapOptions mocap;
  PlantMotorOptions motors;
  std::vector<PlantEvent> events;  // sorted by time_s (stable)
  // haul-sim's real-time tick: frames due (mocap, cyclic CAN) go out on the first tick at or
  // after their time; CAN frames heard are handled on arrival. 1 ms by default; coarser ticks
  // cost fewer system calls (user-mode Linux: tests/e2e/exp3_demo_uml.yaml).
  double tick_s = 0.001;
};

// Throws haul::ConfigError naming the file, the key path and the bad value; robots and sides
// named by events must exist in `team`.
PlantScenario LoadPlantScenario(const std::string& file_path, const TeamConfig& team);
PlantScenario ParsePlantScenario(const std::string& yaml_text, const std::string& source_name,
                                 const TeamConfig& team);

// The plant scenario's schema as documentation rows; events[TYPE].KEY for each event type.
std::vector<FieldDoc> PlantScenarioFields(const TeamConfig& team);

}  // namespace haul::sim
