// haul-odrive-peer: plays ODrive axes on a CAN bus for the cross-process tests and reports,
// one line each, what the host sent them, with the wall-clock time it arrived:
//
//   haul-odrive-peer --bus BUS --nodes 1,2 [--seconds S]
//   vel 1797280000123456789 node 1 0.482   Set_Input_Vel (motor rev/s)
//   state 1797280000123456789 node 1 8     Set_Axis_State (8 closed loop, 1 idle)
//   estop 1797280000123456789 node 2       Estop
//
// The axes answer as an ODrive does (heartbeats, encoder estimates; robot_agent's AxisSim), so
// a haul-agent starts against them. Runs until SIGINT/SIGTERM or S seconds (default 60), then
// prints "peer: done" and exits 0; 2 on bad arguments, 1 when the bus cannot be opened.

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/clock.h"
#include "haul/robot_agent/can_bus.h"
#include "haul/robot_agent/odrive_axis_sim.h"
#include "haul/robot_agent/odrive_can_simple.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

namespace od = haul::can::odrive;

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "haul-odrive-peer: %s\nusage: haul-odrive-peer --bus BUS --nodes L,R "
               "[--seconds S]\n",
               error.c_str());
  std::exit(2);
}

void Report(const haul::Clock& wall, const haul::can::CanFrame& f) {
  const long long t = static_cast<long long>(wall.NowNs());
  const unsigned node = od::NodeOf(f.id);
  if (const auto v = od::DecodeSetInputVel(f)) {
    std::printf("vel %lld node %u %.4f\n", t, node, static_cast<double>(v->vel_rev_s));
  } else if (const auto s = od::DecodeSetAxisState(f)) {
    std::printf("state %lld node %u %u\n", t, node, static_cast<unsigned>(*s));
  } else if (od::CmdOf(f.id) == static_cast<uint32_t>(od::CmdId::kEstop)) {
    std::printf("estop %lld node %u\n", t, node);
  } else {
    return;
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string bus_spec;
  std::vector<od::AxisSimOptions> axes;
  double seconds = 60.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--bus") {
      bus_spec = value;
    } else if (flag == "--nodes") {
      std::stringstream ids(value);
      for (std::string id; std::getline(ids, id, ',');) {
        od::AxisSimOptions o;
        o.node_id = static_cast<uint32_t>(std::atoi(id.c_str()));
        axes.push_back(o);
      }
    } else if (flag == "--seconds") {
      seconds = std::atof(value.c_str());
    } else {
      Usage("unknown flag '" + flag + "'");
    }
  }
  if (argc % 2 == 0) Usage("every flag takes a value");
  if (bus_spec.empty() || axes.empty() || !(seconds > 0)) Usage("--bus and --nodes are required");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    auto bus = haul::can::OpenCanBus(bus_spec);
    const haul::MonotonicClock mono;
    const haul::WallClock wall;
    od::AxisSimPeer peer(*bus, mono, axes,
                         [&wall](int64_t, const haul::can::CanFrame& f) { Report(wall, f); });
    std::printf("peer: %zu axes on %s\n", axes.size(), bus_spec.c_str());
    std::fflush(stdout);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (g_stop == 0 && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haul-odrive-peer: %s\n", e.what());
    return 1;
  }
  std::printf("peer: done\n");
  return 0;
}
