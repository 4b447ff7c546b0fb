#include "plant_axis.h"

#include <cinttypes>
#include <cstdio>

#include "haul/sim/plant.h"

namespace haul::sim {

namespace od = can::odrive;

void EventLog::Add(int64_t t_ns, const std::string& kind, Fields fields) {
  events.push_back({static_cast<double>(t_ns) * 1e-9, kind, std::move(fields)});
}

namespace {
std::string Hex(uint32_t bits) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%08" PRIX32, bits);
  return text;
}
}  // namespace

WheelAxis::WheelAxis(const WheelAxisOptions& options) : options_(options), sim_(options.axis) {}

EventLog::Fields WheelAxis::Name() const {
  return {{"robot", std::to_string(options_.robot_id)},
          {"side", std::string(WheelSideName(options_.side))},
          {"node", std::to_string(options_.axis.node_id)}};
}

namespace {
// The axis's fields, then `more`.
EventLog::Fields With(EventLog::Fields fields, const EventLog::Fields& more) {
  fields.insert(fields.end(), more.begin(), more.end());
  return fields;
}
std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  return text;
}
}  // namespace

void WheelAxis::Handle(const can::CanFrame& frame, int64_t t_ns, EventLog* log) {
  if (silent_) return;
  if (sim_.Handle(frame)) last_feed_ns_ = t_ns;
  LogChanges(t_ns, log);
}

void WheelAxis::Advance(int64_t t_ns, EventLog* log) {
  const bool watched =
      options_.watchdog_timeout_s > 0.0 && sim_.axis_state() == od::AxisState::kClosedLoopControl;
  if (watched && static_cast<double>(t_ns - last_feed_ns_) * 1e-9 > options_.watchdog_timeout_s) {
    sim_.SetAxisError(sim_.axis_error() | kAxisErrorWatchdogTimerExpired);
    log->Add(t_ns, "watchdog_expired",
             With(Name(), {{"timeout_s", Number(options_.watchdog_timeout_s)}}));
  }
  LogChanges(t_ns, log);
  sim_.Advance(t_ns, &pending_);
}

double WheelAxis::ramp_wheel_radps() const {
  return sim_.vel_rev_s() / options_.motor_rev_per_wheel_rad;
}

void WheelAxis::Emit(double wheel_radps, double dt_s, std::vector<can::CanFrame>* out) {
  const double vel = wheel_radps * options_.motor_rev_per_wheel_rad;
  encoder_pos_rev_ += 0.5 * (encoder_vel_rev_s_ + vel) * dt_s;
  encoder_vel_rev_s_ = vel;
  for (const can::CanFrame& f : pending_) {
    if (od::DecodeEncoderEstimates(f)) {
      out->push_back(od::EncodeEncoderEstimates(
          options_.axis.node_id,
          {static_cast<float>(encoder_pos_rev_), static_cast<float>(encoder_vel_rev_s_)}));
    } else {
      out->push_back(f);
    }
  }
  pending_.clear();
}

void WheelAxis::SetSilent(bool silent, int64_t t_ns, EventLog* log) {
  silent_ = silent;
  sim_.SetSilent(silent);
  log->Add(t_ns, silent ? "controller_silent" : "controller_back", Name());
}

void WheelAxis::SetAxisError(uint32_t axis_error, int64_t t_ns, EventLog* log) {
  sim_.SetAxisError(axis_error);
  LogChanges(t_ns, log);
}

void WheelAxis::LogChanges(int64_t t_ns, EventLog* log) {
  if (sim_.axis_state() == od::AxisState::kClosedLoopControl &&
      logged_state_ != od::AxisState::kClosedLoopControl) {
    last_feed_ns_ = t_ns;  // entering closed loop starts the watchdog afresh
  }
  if (sim_.axis_error() != logged_error_) {
    logged_error_ = sim_.axis_error();
    log->Add(t_ns, "axis_error", With(Name(), {{"axis_error", Hex(logged_error_)}}));
  }
  if (sim_.axis_state() != logged_state_) {
    log->Add(t_ns, "axis_state",
             With(Name(), {{"state", od::ToString(sim_.axis_state())},
                           {"previous", od::ToString(logged_state_)}}));
    logged_state_ = sim_.axis_state();
  }
}

}  // namespace haul::sim
