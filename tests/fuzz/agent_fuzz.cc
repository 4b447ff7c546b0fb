// libFuzzer target over the robot agent's inputs: CAN frames from the controllers (and anything
// else on the bus), RobotCommands with any numbers and stamps, liveliness events and time, in
// any order (built with clang++ -fsanitize=fuzzer,address,undefined by tests/fuzz/CMakeLists.txt).
// Beyond "no crash, no UB", after every step it checks what reaches the wheels:
// - every frame is for one of the robot's own two controllers (no foreign node);
// - every Set_Input_Vel is finite and within max_wheel_speed_radps * gear_ratio at the motor;
// - in FAULT, and once cmd_timeout_s + stop_ramp_s have passed since the last accepted command,
//   the speed sent is zero;
// - the status it publishes is finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "haul/robot_agent/agent.h"

namespace {

namespace od = haul::can::odrive;
constexpr double kTwoPi = 6.283185307179586;

// Records what the agent sends; never pushes back.
class RecordingBus final : public haul::can::CanBus {
 public:
  haul::can::SendResult Send(const haul::can::CanFrame& frame) override {
    sent.push_back(frame);
    return haul::can::SendResult::kOk;
  }
  using haul::can::CanBus::Receive;
  haul::can::ReceiveResult Receive(haul::can::CanFrame*, int, haul::can::ReceiveInfo*) override {
    return haul::can::ReceiveResult::kTimeout;
  }
  std::string Name() const override { return "fuzz"; }
  std::string InterfaceName() const override { return "fuzz"; }
  std::string last_error() const override { return ""; }
  haul::can::CanBusCounters counters() const override { return {}; }
  std::vector<haul::can::CanFrame> sent;
};

// Reads the fuzzer's bytes in order; zeros once they run out.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  uint8_t U8() { return at_ < size_ ? data_[at_++] : 0; }
  template <typename T>
  T Raw() {
    T v{};
    uint8_t b[sizeof(T)] = {};
    for (auto& x : b) x = U8();
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

haul::RobotConfig Robot(Bytes* in) {
  haul::RobotConfig r;
  r.id = 1;
  r.can.left_node_id = 1 + in->U8() % 31;
  r.can.right_node_id = 32 + in->U8() % 32;
  r.gear_ratio = 1.0 + in->U8() % 40;  // within the bounds table, motor <= 2000 rev/s
  r.left_direction = (in->U8() & 1) ? 1 : -1;
  haul::Validate(haul::TeamConfig{"fuzz", "team", "payload", {}, {}, {r}, {}, {}});
  return r;
}

haul::can::CanFrame FeedbackFrame(Bytes* in, const haul::RobotConfig& r) {
  const uint8_t kind = in->U8();
  const uint32_t node = (kind & 1) ? r.can.right_node_id : r.can.left_node_id;
  switch (kind >> 1 & 3) {
    case 0: {
      od::Heartbeat h;
      h.axis_error = (kind & 8) ? in->Raw<uint32_t>() : 0;
      h.axis_state =
          (kind & 16) ? static_cast<od::AxisState>(in->U8()) : od::AxisState::kClosedLoopControl;
      return od::EncodeHeartbeat(node, h);
    }
    case 1:
      return od::EncodeEncoderEstimates(node, {in->Raw<float>(), in->Raw<float>()});
    case 2: {  // anything at all
      haul::can::CanFrame f;
      f.id = in->Raw<uint32_t>() & 0x1FFFFFFF;
      f.extended = (kind & 8) != 0;
      f.remote = (kind & 16) != 0;
      f.error = (kind & 32) != 0;
      f.len = in->U8() % 9;
      for (auto& b : f.data) b = in->U8();
      return f;
    }
    default:
      return od::EncodeHeartbeat(node, {0, od::AxisState::kClosedLoopControl, 0});
  }
}

haul::msg::RobotCommand Command(Bytes* in, const haul::Clock& wall, uint64_t* seq) {
  const uint8_t kind = in->U8();
  haul::msg::RobotCommand c;
  c.robot_id = (kind & 1) ? in->Raw<uint32_t>() : 1;
  c.sequence_number = (kind & 2) ? in->Raw<uint64_t>() : ++*seq;
  c.mode = static_cast<haul::msg::RobotMode>((kind & 4) ? in->U8() : (kind >> 3 & 1));
  c.created_at_ns = (kind & 16) ? in->Raw<int64_t>() : wall.NowNs();
  c.expires_ns = (kind & 32) ? in->Raw<int64_t>() : wall.NowNs() + 200000000;
  if (kind & 64) {
    c.twist = {in->Raw<double>(), in->Raw<double>()};
  } else {  // small finite speeds, so the accepted path is reached often
    c.twist = {static_cast<int8_t>(in->U8()) / 400.0, static_cast<int8_t>(in->U8()) / 60.0};
  }
  c.target_heading_rad = (kind & 128) ? in->Raw<double>() : 0.0;
  return c;
}

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "agent_fuzz: broken: %s\n", what);
    std::abort();
  }
}

// What one step put on the bus, judged against the robot's limits and state.
void CheckSent(const std::vector<haul::can::CanFrame>& sent, const haul::RobotConfig& r,
               bool must_be_zero) {
  const double limit_rev_s = r.max_wheel_speed_radps * r.gear_ratio / kTwoPi * (1.0 + 1e-6);
  for (const haul::can::CanFrame& f : sent) {
    const uint32_t node = od::NodeOf(f.id);
    Check(!f.extended && (node == r.can.left_node_id || node == r.can.right_node_id),
          "a frame to a foreign node");
    if (const auto v = od::DecodeSetInputVel(f)) {
      Check(std::isfinite(v->vel_rev_s) && std::isfinite(v->torque_ff_nm), "non-finite setpoint");
      Check(std::abs(v->vel_rev_s) <= limit_rev_s, "setpoint over the limit");
      Check(!must_be_zero || v->vel_rev_s == 0.0f, "non-zero speed in fault or after the timeout");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const haul::RobotConfig robot = Robot(&in);
  haul::ManualClock wall(1800000000LL * 1000000000LL);
  RecordingBus bus;
  haul::agent::Agent agent(robot, bus, wall);
  int64_t now = 1000000000;
  int64_t last_accept_ns = -1;
  uint64_t accepted = 0, seq = 0;
  const int64_t quiet_ns =
      static_cast<int64_t>((robot.cmd_timeout_s + robot.agent.stop_ramp_s + 0.25) * 1e9);
  agent.Start(now);
  for (int ops = 0; !in.empty() && ops < 2000; ++ops) {
    const uint8_t op = in.U8();
    switch (op % 6) {
      case 0:
        agent.OnFrame(FeedbackFrame(&in, robot), now);
        break;
      case 5:  // the reader caught up at some time: now, earlier, later, or going backwards
        agent.OnBusDrained(now + static_cast<int8_t>(in.U8()) * 10000000LL);
        break;
      case 1:
        agent.OnCommand(Command(&in, wall, &seq), now);
        if (agent.counters().accepted != accepted) last_accept_ns = now;
        accepted = agent.counters().accepted;
        break;
      case 2:
        agent.OnPlannerLiveliness(op >> 3 & 1, now);
        break;
      case 3:  // a jump of the wall clock (NTP), either way
        wall.AdvanceNs(static_cast<int8_t>(in.U8()) * 10000000LL);
        break;
      default: {
        const int64_t dt = 1000000LL * (1 + in.U8() % 100);
        now += dt;
        wall.AdvanceNs(dt);
        bus.sent.clear();
        agent.Step(now);
        const haul::msg::RobotStatus s = agent.Status(now);
        const bool quiet = last_accept_ns < 0 || now - last_accept_ns > quiet_ns;
        CheckSent(bus.sent, robot, s.state == haul::msg::AgentState::kFault || quiet);
        Check(haul::msg::CheckRobotStatus(s).empty(), "a non-finite status");
        agent.TakeLog();
      }
    }
  }
  return 0;
}
