// haul-sim-peer: a stand-in for one robot's agent on the CAN bus, for the haul-sim process test.
// Starts two ODrive axes as haul-agent does (Set_Controller_Mode VELOCITY/VEL_RAMP, Set_Axis_State
// CLOSED_LOOP_CONTROL), waits for their heartbeats to report it, streams Set_Input_Vel at 50 Hz
// for --seconds, then falls silent (as a killed agent would).
//   haul-sim-peer --bus SPEC --left NODE --right NODE --rev-s V --seconds S
// Exit status: 0 both heartbeats reported closed-loop control, 1 not within 3 s, 2 bad arguments.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "haul/common/clock.h"
#include "haul/robot_agent/can_bus.h"
#include "haul/robot_agent/odrive_can_simple.h"

namespace {

namespace od = haul::can::odrive;

struct Args {
  std::string bus;
  uint32_t left = 1, right = 2;
  float rev_s = 1.0f;
  double seconds = 2.0;
};

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], v = argv[i + 1];
    if (flag == "--bus")
      a.bus = v;
    else if (flag == "--left")
      a.left = static_cast<uint32_t>(std::stoul(v));
    else if (flag == "--right")
      a.right = static_cast<uint32_t>(std::stoul(v));
    else if (flag == "--rev-s")
      a.rev_s = std::stof(v);
    else if (flag == "--seconds")
      a.seconds = std::stod(v);
    else {
      std::fprintf(stderr, "haul-sim-peer: unknown flag '%s'\n", flag.c_str());
      std::exit(2);
    }
  }
  if (a.bus.empty() || argc % 2 == 0) {
    std::fprintf(stderr,
                 "usage: haul-sim-peer --bus SPEC --left N --right N --rev-s V --seconds S\n");
    std::exit(2);
  }
  return a;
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

}  // namespace

int main(int argc, char** argv) {
  const Args a = Parse(argc, argv);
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
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("haul-sim-peer: nodes %u and %u report closed_loop_control\n", a.left, a.right);
  std::fflush(stdout);
  const int64_t drive_start = clock.NowNs();
  while (clock.NowNs() - drive_start < static_cast<int64_t>(a.seconds * 1e9)) {
    bus->Send(od::EncodeSetInputVel(a.left, {a.rev_s, 0.0f}));
    bus->Send(od::EncodeSetInputVel(a.right, {-a.rev_s, 0.0f}));  // mirrored right motor
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("haul-sim-peer: streamed Set_Input_Vel %g rev/s for %g s, now silent\n", a.rev_s,
              a.seconds);
  return 0;
}
