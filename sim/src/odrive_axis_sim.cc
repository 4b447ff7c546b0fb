#include "haul/sim/odrive_axis_sim.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace haul::can::odrive {

bool AxisSim::Handle(const CanFrame& frame) {
  if (frame.error || frame.extended || NodeOf(frame.id) != options_.node_id) return false;
  ++frames_handled_;
  if (const auto state = DecodeSetAxisState(frame)) {
    // A controller with a latched error refuses to close the loop.
    if (*state == AxisState::kClosedLoopControl && axis_error_ != 0) return true;
    state_ = *state;
  } else if (const auto mode = DecodeSetControllerMode(frame)) {
    mode_ = *mode;
  } else if (const auto input = DecodeSetInputVel(frame)) {
    input_vel_rev_s_ = input->vel_rev_s;
  } else if (IsEstop(frame)) {
    SetAxisError(axis_error_ | kAxisErrorEstopRequested);
  } else if (IsClearErrors(frame)) {
    axis_error_ = 0;
  }
  return true;
}

void AxisSim::SetAxisError(uint32_t axis_error) {
  axis_error_ = axis_error;
  if (axis_error != 0) state_ = AxisState::kIdle;
}

void AxisSim::Advance(int64_t now_ns, std::vector<CanFrame>* out) {
  if (!started_) {
    started_ = true;
    last_ns_ = next_heartbeat_ns_ = next_encoder_ns_ = now_ns;
  }
  const double dt_s = static_cast<double>(now_ns - last_ns_) * 1e-9;
  last_ns_ = now_ns;
  const double target = state_ == AxisState::kClosedLoopControl && std::isfinite(input_vel_rev_s_)
                            ? input_vel_rev_s_
                            : 0.0;
  const double step = options_.vel_ramp_rev_s2 > 0.0 ? options_.vel_ramp_rev_s2 * dt_s : 1e30;
  const double previous = vel_rev_s_;
  vel_rev_s_ += std::clamp(target - vel_rev_s_, -step, step);
  pos_rev_ += 0.5 * (previous + vel_rev_s_) * dt_s;
  if (silent_) return;
  if (now_ns >= next_heartbeat_ns_) {
    out->push_back(EncodeHeartbeat(options_.node_id, {axis_error_, state_}));
    next_heartbeat_ns_ = now_ns + static_cast<int64_t>(options_.heartbeat_period_s * 1e9);
  }
  if (now_ns >= next_encoder_ns_) {
    out->push_back(EncodeEncoderEstimates(
        options_.node_id, {static_cast<float>(pos_rev_), static_cast<float>(vel_rev_s_)}));
    next_encoder_ns_ = now_ns + static_cast<int64_t>(options_.encoder_period_s * 1e9);
  }
}

AxisSimPeer::AxisSimPeer(CanBus& bus, const Clock& clock, const std::vector<AxisSimOptions>& axes,
                         OnFrame on_frame)
    : bus_(bus), clock_(clock), on_frame_(std::move(on_frame)) {
  for (const AxisSimOptions& o : axes) axes_.emplace_back(o);
  thread_ = std::thread([this] { Run(); });
}

AxisSimPeer::~AxisSimPeer() {
  running_ = false;
  thread_.join();
}

void AxisSimPeer::SetSilent(size_t axis, bool silent) {
  std::lock_guard<std::mutex> lock(mutex_);
  axes_.at(axis).SetSilent(silent);
}

void AxisSimPeer::SetAxisError(size_t axis, uint32_t axis_error) {
  std::lock_guard<std::mutex> lock(mutex_);
  axes_.at(axis).SetAxisError(axis_error);
}

AxisState AxisSimPeer::axis_state(size_t axis) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return axes_.at(axis).axis_state();
}

void AxisSimPeer::Run() {
  std::vector<CanFrame> out;
  while (running_) {
    CanFrame f;
    while (bus_.Receive(&f, 1) == ReceiveResult::kFrame) {
      const int64_t t = clock_.NowNs();
      if (on_frame_) on_frame_(t, f);
      std::lock_guard<std::mutex> lock(mutex_);
      for (AxisSim& a : axes_) a.Handle(f);
    }
    out.clear();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (AxisSim& a : axes_) a.Advance(clock_.NowNs(), &out);
    }
    for (const CanFrame& frame : out) bus_.Send(frame);
  }
}

}  // namespace haul::can::odrive
