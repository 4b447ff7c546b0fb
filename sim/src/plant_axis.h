#pragma once
// One wheel's motor controller in the plant: an ODrive axis (AxisSim) plus the firmware's axis
// watchdog, the silent fault, the wheel's own encoder and a log of what changed. Internal to
// haul_plant.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/sim/odrive_axis_sim.h"
#include "haul/sim/events_log.h"
#include "haul/sim/plant_scenario.h"

namespace haul::sim {

// The events log's entries (haul/sim/events_log.h), collected in order.
struct EventLog {
  using Fields = std::vector<std::pair<std::string, std::string>>;
  std::vector<SimEvent> events;
  void Add(int64_t t_ns, const std::string& kind, Fields fields);
};

struct WheelAxisOptions {
  uint32_t robot_id = 0;
  WheelSide side = WheelSide::kLeft;
  can::odrive::AxisSimOptions axis;
  double watchdog_timeout_s = 0.5;                                      // 0: disabled
  double motor_rev_per_wheel_rad = 1.0 / (2 * 3.14159265358979323846);  // gear x direction / 2 pi
};

class WheelAxis {
 public:
  explicit WheelAxis(const WheelAxisOptions& options);

  // A frame from the bus at `t_ns`; one addressed to this node feeds the watchdog. A silent
  // axis hears nothing.
  void Handle(const can::CanFrame& frame, int64_t t_ns, EventLog* log);
  // Watchdog check and ramp up to `t_ns`; the cyclic frames due wait for Emit.
  void Advance(int64_t t_ns, EventLog* log);
  // The speed the ramp asks of the wheel now (rad/s at the wheel).
  double ramp_wheel_radps() const;
  // The wheel turned at `wheel_radps` over the last `dt_s`: integrates the encoder, and appends
  // the frames due with the encoder's values.
  void Emit(double wheel_radps, double dt_s, std::vector<can::CanFrame>* out);

  void SetSilent(bool silent, int64_t t_ns, EventLog* log);
  void SetAxisError(uint32_t axis_error, int64_t t_ns, EventLog* log);

  const can::odrive::AxisSim& sim() const { return sim_; }
  // robot, side and node: the fields that name this axis in the events log.
  EventLog::Fields Name() const;  // robot, side, node: what names this axis in the log

 private:
  void LogChanges(int64_t t_ns, EventLog* log);

  WheelAxisOptions options_;
  can::odrive::AxisSim sim_;
  bool silent_ = false;
  int64_t last_feed_ns_ = 0;
  can::odrive::AxisState logged_state_ = can::odrive::AxisState::kIdle;
  uint32_t logged_error_ = 0;
  double encoder_pos_rev_ = 0.0;
  double encoder_vel_rev_s_ = 0.0;
  std::vector<can::CanFrame> pending_;
};

}  // namespace haul::sim
