#pragma once
// One ODrive axis seen from the bus: what a test peer, a benchmark or the plant simulator plays
// to stand in for a real motor controller speaking CAN Simple.
//
//   haul::can::odrive::AxisSim axis(options);  // options.node_id = 1, ...
//   axis.Handle(frame);             // Set_Axis_State, Set_Controller_Mode, Set_Input_Vel, Estop
//   axis.Advance(now_ns, &out);     // moves the motor and appends due Heartbeat/Encoder frames
//
// The motor follows the velocity setpoint at `vel_ramp_rev_s2` while in CLOSED_LOOP_CONTROL
// and coasts to a stop (same ramp) otherwise. Not thread-safe.
//
// Target haul::odrive_sim (sim/CMakeLists.txt), beside the plant that drives its axes; it
// keeps the namespace of the codec it speaks (haul/can/odrive_can_simple.h).

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"

namespace haul::can::odrive {

struct AxisSimOptions {
  uint32_t node_id = 0;
  double heartbeat_period_s = 0.1;  // ODrive's default heartbeat rate
  double encoder_period_s = 0.01;   // Get_Encoder_Estimates cyclic rate
  double vel_ramp_rev_s2 = 50.0;    // <= 0: the motor follows the setpoint at once
};

class AxisSim {
 public:
  explicit AxisSim(const AxisSimOptions& options) : options_(options) {}

  // Applies a host command addressed to this node; false for frames that are not.
  bool Handle(const CanFrame& frame);
  // Integrates the motor up to `now_ns` and appends the cyclic frames that are due (none while
  // silent). The first call only sets the time origin.
  void Advance(int64_t now_ns, std::vector<CanFrame>* out);

  // Fault injection.
  void SetSilent(bool silent) { silent_ = silent; }
  void SetAxisError(uint32_t axis_error);  // non-zero: drops to IDLE as ODrive does

  AxisState axis_state() const { return state_; }
  uint32_t axis_error() const { return axis_error_; }
  ControllerMode controller_mode() const { return mode_; }
  float input_vel_rev_s() const { return input_vel_rev_s_; }
  double vel_rev_s() const { return vel_rev_s_; }
  double pos_rev() const { return pos_rev_; }
  uint64_t frames_handled() const { return frames_handled_; }

 private:
  AxisSimOptions options_;
  AxisState state_ = AxisState::kIdle;
  uint32_t axis_error_ = 0;
  ControllerMode mode_{ControlMode::kVelocity, InputMode::kPassthrough};
  float input_vel_rev_s_ = 0.0f;
  double vel_rev_s_ = 0.0;
  double pos_rev_ = 0.0;
  bool silent_ = false;
  bool started_ = false;
  int64_t last_ns_ = 0;
  int64_t next_heartbeat_ns_ = 0;
  int64_t next_encoder_ns_ = 0;
  uint64_t frames_handled_ = 0;
};

// Plays several axes on a real bus from a thread of its own: every millisecond it hands the
// frames received to the axes, calls `on_frame` with each (receive time on `clock`), advances
// the axes and sends their cyclic frames. `bus` and `clock` must outlive the peer; the
// destructor stops the thread. Methods are thread-safe; `on_frame` runs on the peer's thread.
class AxisSimPeer {
 public:
  using OnFrame = std::function<void(int64_t t_ns, const CanFrame& frame)>;
  AxisSimPeer(CanBus& bus, const Clock& clock, const std::vector<AxisSimOptions>& axes,
              OnFrame on_frame = {});
  ~AxisSimPeer();
  AxisSimPeer(const AxisSimPeer&) = delete;
  AxisSimPeer& operator=(const AxisSimPeer&) = delete;

  void SetSilent(size_t axis, bool silent);
  void SetAxisError(size_t axis, uint32_t axis_error);
  AxisState axis_state(size_t axis) const;

 private:
  void Run();

  CanBus& bus_;
  const Clock& clock_;
  OnFrame on_frame_;
  mutable std::mutex mutex_;
  std::vector<AxisSim> axes_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace haul::can::odrive
