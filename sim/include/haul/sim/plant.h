#pragma once
// The plant simulator's model (haul-sim without its sockets): what stands in for the robots'
// motor controllers, the robots, the payload and the mocap system.
//
//   haul::sim::Plant plant(team, scenario, options);
//   plant.HandleFrame(frame);        // every CAN frame heard on the bus
//   plant.Advance(t_ns, &out);       // moves everything to t_ns (since the start)
//   bus.Send(out.can_frames...);     // heartbeats, encoder estimates, flood frames
//   server.Send(Encode(out.mocap_frames...));  // NatNet frames now due
//
// - Each wheel is one ODrive axis (haul::can::odrive::AxisSim: CAN Simple, velocity ramp, axis
//   states, errors) at the team config's node id, plus the firmware's axis watchdog: in
//   CLOSED_LOOP_CONTROL an axis that hears no command addressed to it for watchdog_timeout_s
//   latches AXIS_ERROR_WATCHDOG_TIMER_EXPIRED (0x800) and drops to IDLE, so its motor stops.
//   (ODrive 0.5 feeds the watchdog on every CAN Simple command for the axis.)
// - A silent controller is off the bus: it sends nothing and hears nothing (so its own
//   watchdog stops its wheel).
// - The motor drives the wheel at the ramped speed plus white noise (wheel_speed_noise_radps,
//   drawn every sub-step while the ramp asks for a non-zero speed), through a first-order lag
//   (motors.lag_s); the robot moves on that speed times (1 - slip_fraction) (sim/team_sim.h);
//   the encoder estimates report the wheel as it turns (motor turns = wheel turns x gear_ratio
//   x direction). The payload is the rigid fit of the true formation onto the robots.
// - Mocap frames are captured at mocap.rate_hz from the true poses plus noise, held back by
//   latency_s, and lost in dropouts; they are in Motive's frame (up_axis y: x_M = x_W,
//   y_M = height, z_M = -y_W; the heading is a turn about +y_M), the payload first (id 1), then
//   the robots in config order (ids 2, 3, ...), named by their mocap_body.
// Time is whatever t_ns the caller passes; nothing here sleeps, reads a clock or throws after
// construction. Not thread-safe.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/common/se2.h"
#include "haul/common/team_config.h"
#include "haul/natnet/natnet.h"
#include "haul/planner/formation.h"
#include "haul/sim/events_log.h"
#include "haul/sim/odrive_axis_sim.h"
#include "haul/sim/plant_scenario.h"

namespace haul::sim {

inline constexpr uint32_t kAxisErrorWatchdogTimerExpired = can::odrive::kAxisErrorWatchdogTimerExpired;

struct PlantOptions {
  uint64_t seed = 1;                  // every random draw (noise, dropouts, drops) from it
  double integration_step_s = 0.002;  // longest kinematic sub-step
  // False on success; `error` names the bad field and its value.
  bool IsValid(std::string* error) const;
};

// What the plant really does at one instant (the ground truth).
struct PlantTruth {
  double t_s = 0.0;
  Pose2 payload_W;
  std::vector<Pose2> robots_W;                     // config order
  std::vector<planner::WheelSpeeds> wheels_radps;  // as the wheels turn (after ramp, lag, stops)
};

struct PlantCounters {
  uint64_t frames_heard = 0;        // frames handed to HandleFrame
  uint64_t frames_dropped_in = 0;   // lost to can_drop before a controller heard them
  uint64_t frames_dropped_out = 0;  // controller frames lost to can_drop
  uint64_t flood_frames = 0;
  uint64_t mocap_frames = 0;          // frames due for sending so far
  uint64_t mocap_frames_dropped = 0;  // captured but lost (dropout event or probability)
};

// What became due during one Advance.
struct PlantOutput {
  std::vector<can::CanFrame> can_frames;
  std::vector<mocap::FrameOfData> mocap_frames;  // transmit_ticks = the due time in ns
  void Clear() {
    can_frames.clear();
    mocap_frames.clear();
  }
};

class Plant {
 public:
  // `team` must have passed haul::Validate and `scenario` come from LoadPlantScenario against
  // it. Throws std::invalid_argument naming the field for invalid options.
  Plant(const TeamConfig& team, const PlantScenario& scenario, const PlantOptions& options);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // A frame heard on the bus, at the time of the last Advance, or at `heard_ns` (ns since the
  // start, not before the last Advance): the time it feeds the axis watchdog with.
  void HandleFrame(const can::CanFrame& frame);
  void HandleFrame(const can::CanFrame& frame, int64_t heard_ns);
  // Applies the events due, moves the controllers, robots and payload to `t_ns` (ns since the
  // start; the first call may be 0) and appends what is due to `out`. Earlier times are ignored.
  void Advance(int64_t t_ns, PlantOutput* out);

  PlantTruth Truth() const;
  // The events-log entries since the last call (haul/sim/events_log.h).
  std::vector<SimEvent> TakeLog();
  PlantCounters counters() const;
  // Closest approach of the payload centroid and of each robot to each obstacle's edge.
  std::string ObstacleReport() const;

  // What MODELDEF says (rigid bodies named as in the team config) and the frames' layout.
  mocap::ModelDef model_def() const;
  mocap::NatNetVersion natnet_version() const;

  // The controller of one wheel; robot in config order.
  const can::odrive::AxisSim& axis(size_t robot, WheelSide side) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A pose in W as Motive streams it (position and quaternion in Motive's frame, tracked).
mocap::RigidBodyPose ToMotive(MocapUpAxis up, const Pose2& X_W, double height_m);

// The --truth CSV: header "t_s,payload_x_m,payload_y_m,payload_yaw_rad,r<ID>_x_m,r<ID>_y_m,
// r<ID>_yaw_rad,r<ID>_left_radps,r<ID>_right_radps,..." (robots in config order) and rows.
std::string TruthCsvHeader(const TeamConfig& team);
std::string TruthCsvRow(const PlantTruth& truth);

}  // namespace haul::sim
