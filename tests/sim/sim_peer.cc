// haul-sim-peer: a stand-in for one robot's agent on the CAN bus, for the haul-sim process test.
// Starts two ODrive axes as haul-agent does (Set_Controller_Mode VELOCITY/VEL_RAMP, Set_Axis_State
// CLOSED_LOOP_CONTROL), waits for their heartbeats to report it, streams Set_Input_Vel at 50 Hz
// for --seconds, then falls silent (as a killed agent would).
//   haul-sim-peer --bus SPEC --left NODE --right NODE --rev-s V --seconds S
// Exit status: 0 both heartbeats reported closed-loop control, 1 not within 3 s, 2 bad arguments.

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "haul/can/can_bus.h"
#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"
#include "haul/common/process.h"

namespace {

namespace od = haul::can::odrive;

constexpr haul::Bound kRevS{-haul::bounds::kMotorSpeedRevS.max, haul::bounds::kMotorSpeedRevS.max,
                            "rev/s"};

struct Args {
  std::string bus;
  uint32_t left = 1, right = 2;
  double rev_s = 1.0;
  double seconds = 2.0;
};

// The flags into `a`; the node ids through `left` and `right` (Flags::Integer reads an int).
haul::Flags MakeFlags(Args* a, int* left, int* right) {
  haul::Flags flags("haul-sim-peer", "--bus SPEC --left NODE --right NODE --rev-s V --seconds S");
  flags.Text("--bus", "SPEC", &a->bus, "the CAN bus haul-sim plays on")
      .Require()
      .Integer("--left", "NODE", left, haul::bounds::kCanNodeId, "left motor's CAN node id (1)")
      .Integer("--right", "NODE", right, haul::bounds::kCanNodeId, "right motor's CAN node id (2)")
      .Number("--rev-s", "V", &a->rev_s, kRevS,
              "Set_Input_Vel of the left motor; the right one mirrored (1)")
      .Number("--seconds", "S", &a->seconds, haul::bounds::kDurationS,
              "how long to stream Set_Input_Vel (2)")
      .Footer(
          "exit: 0 both heartbeats reported closed-loop control, 1 not within 3 s, "
          "2 bad arguments\n");
  return flags;
}

// Drains the bus; true once both nodes' heartbeats said CLOSED_LOOP_CONTROL.
bool HeardClosedLoop(haul::can::CanBus& bus, const Args& a, bool* left, bool* right) {
  haul::can::CanFrame f;
  while (bus.Receive(&f, 0) == haul::can::ReceiveResult::kFrame) {
    const auto hb = od::DecodeHeartbeat(f);
    if (!hb || hb->axis_state != od::AxisState::kClosedLoopControl) continue;
    if (od::NodeOf(f.id) == a.left) *left = true;
    if (od::NodeOf(f.id) == a.right) *right = true;
  }
  return *left && *right;
}

// The peer's run once the flags are read.
haul::Outcome Run(const Args& a) {
  auto bus = haul::can::OpenCanBus(a.bus, {{od::NodeFilter(a.left), od::NodeFilter(a.right)}});
  for (const uint32_t node : {a.left, a.right}) {
    bus->Send(
        od::EncodeSetControllerMode(node, {od::ControlMode::kVelocity, od::InputMode::kVelRamp}));
    bus->Send(od::EncodeSetAxisState(node, od::AxisState::kClosedLoopControl));
  }
  const haul::MonotonicClock clock;
  const int64_t start = clock.NowNs();
  bool left = false, right = false;
  while (!HeardClosedLoop(*bus, a, &left, &right)) {
    if (clock.NowNs() - start > 3000000000) {
      std::printf("haul-sim-peer: no closed_loop_control heartbeat (left %d, right %d)\n", left,
                  right);
      return haul::kExitRuntime;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("haul-sim-peer: nodes %u and %u report closed_loop_control\n", a.left, a.right);
  std::fflush(stdout);
  const float rev_s = static_cast<float>(a.rev_s);
  const int64_t drive_start = clock.NowNs();
  while (clock.NowNs() - drive_start < static_cast<int64_t>(a.seconds * 1e9)) {
    bus->Send(od::EncodeSetInputVel(a.left, {rev_s, 0.0f}));
    bus->Send(od::EncodeSetInputVel(a.right, {-rev_s, 0.0f}));  // mirrored right motor
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("haul-sim-peer: streamed Set_Input_Vel %g rev/s for %g s, now silent\n", rev_s,
              a.seconds);
  return haul::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  int left = 1, right = 2;
  haul::Flags flags = MakeFlags(&a, &left, &right);
  return haul::RunMain(flags, argc, argv, [&](const haul::StopSignal&) {
    a.left = static_cast<uint32_t>(left);
    a.right = static_cast<uint32_t>(right);
    return Run(a);
  });
}
