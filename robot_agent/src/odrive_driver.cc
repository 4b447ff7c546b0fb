// MotorDriver for ODrive CAN Simple.
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "haul/can/odrive_can_simple.h"
#include "haul/robot_agent/motor_driver.h"

namespace haul::agent {
namespace {

namespace od = can::odrive;

class OdriveDriver final : public MotorDriver {
 public:
  explicit OdriveDriver(uint32_t node_id) : node_id_(node_id) {}

  uint32_t node_id() const override { return node_id_; }
  std::vector<can::CanFilter> ReceiveFilters() const override { return {od::NodeFilter(node_id_)}; }

  bool Handle(const can::CanFrame& frame, int64_t now_ns,
              std::vector<can::CanFrame>* /*out*/) override {
    if (frame.error || frame.extended || od::NodeOf(frame.id) != node_id_) return false;
    if (const auto hb = od::DecodeHeartbeat(frame)) {
      feedback_.last_status_ns = now_ns;
      feedback_.enabled = hb->axis_state == od::AxisState::kClosedLoopControl;
      feedback_.error = hb->axis_error != 0;
      axis_error_ = hb->axis_error;
      feedback_.state = od::ToString(hb->axis_state);
      feedback_.error_text.clear();
      if (feedback_.error) {
        char text[32];
        std::snprintf(text, sizeof(text), "axis error 0x%08X", hb->axis_error);
        feedback_.error_text = text;
      }
      return true;
    }
    if (const auto enc = od::DecodeEncoderEstimates(frame)) {
      if (!std::isfinite(enc->vel_rev_s) || !std::isfinite(enc->pos_rev)) {
        ++feedback_.nonfinite_dropped;
        return true;
      }
      feedback_.last_encoder_ns = now_ns;
      feedback_.vel_rev_s = enc->vel_rev_s;
      feedback_.pos_rev = enc->pos_rev;
      return true;
    }
    return true;  // our node, a message we do not use (e.g. our own commands echoed)
  }

  void Enable(std::vector<can::CanFrame>* out) override {
    out->push_back(od::EncodeSetControllerMode(
        node_id_, {od::ControlMode::kVelocity, od::InputMode::kVelRamp}));
    out->push_back(od::EncodeSetAxisState(node_id_, od::AxisState::kClosedLoopControl));
  }
  void Velocity(double motor_rev_s, std::vector<can::CanFrame>* out) override {
    // Beyond float32's range the conversion itself would be undefined.
    const bool sendable =
        std::isfinite(motor_rev_s) && std::abs(motor_rev_s) <= std::numeric_limits<float>::max();
    const float vel = sendable ? static_cast<float>(motor_rev_s) : 0.0f;
    out->push_back(od::EncodeSetInputVel(node_id_, {vel, 0.0f}));
  }
  void Disable(std::vector<can::CanFrame>* out) override {
    Velocity(0.0, out);
    out->push_back(od::EncodeSetAxisState(node_id_, od::AxisState::kIdle));
  }
  void Estop(std::vector<can::CanFrame>* out) override {
    out->push_back(od::EncodeEstop(node_id_));
  }
  bool ClearWatchdogError(std::vector<can::CanFrame>* out) override {
    if (axis_error_ != od::kAxisErrorWatchdogTimerExpired) return false;
    out->push_back(od::EncodeClearErrors(node_id_));
    return true;
  }
  const AxisFeedback& feedback() const override { return feedback_; }

 private:
  uint32_t node_id_;
  uint32_t axis_error_ = 0;  // from the last heartbeat
  AxisFeedback feedback_;
};

}  // namespace

std::unique_ptr<MotorDriver> MakeMotorDriver(CanProtocol protocol, uint32_t node_id) {
  switch (protocol) {
    case CanProtocol::kOdriveCanSimple:
      if (node_id > od::kMaxNodeId) {
        throw std::invalid_argument("robot_agent: odrive_cansimple node id must be 0..63, got " +
                                    std::to_string(node_id));
      }
      return std::make_unique<OdriveDriver>(node_id);
  }
  throw std::invalid_argument("robot_agent: unknown CAN protocol " +
                              std::to_string(static_cast<uint32_t>(protocol)));
}

}  // namespace haul::agent
