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
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "haul/can/can_bus.h"
#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/sim/odrive_axis_sim.h"

namespace {

namespace od = haul::can::odrive;


struct Args {
  std::string bus_spec;
  std::vector<od::AxisSimOptions> axes;
  double seconds = 60.0;
};

// "1,2": one axis per node id.
std::string ReadNodes(const std::string& value, std::vector<od::AxisSimOptions>* axes) {
  const std::string want =
      "expected node ids L,R in " + haul::DescribeBound(haul::bounds::kCanNodeId) + ", got '" + value + "'";
  std::stringstream ids(value);
  for (std::string id; std::getline(ids, id, ',');) {
    long long node = 0;
    std::string error;
    if (!haul::ParseWhole(id, haul::bounds::kCanNodeId, &node, &error)) return want;
    od::AxisSimOptions o;
    o.node_id = static_cast<uint32_t>(node);
    axes->push_back(o);
  }
  return axes->empty() ? want : "";
}

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-odrive-peer", "--bus BUS --nodes L,R [--seconds S]");
  flags.Text("--bus", "BUS", &a->bus_spec, "CAN bus: IFACE, socketcan:IFACE or unixbus:NAME")
      .Require()
      .Custom(
          "--nodes", "L,R", [a](const std::string& v) { return ReadNodes(v, &a->axes); },
          "the axes' CAN node ids")
      .Require()
      .Number("--seconds", "S", &a->seconds, haul::bounds::kDurationS,
              "run this long at most (default 60)")
      .Footer(
          "exit: 0 done (S seconds or SIGINT/SIGTERM), 1 the bus cannot be opened, 2 bad "
          "arguments\n");
  return flags;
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

// The axes on the bus until `stop` or args.seconds.
void Play(const Args& args, const haul::StopSignal& stop) {
  auto bus = haul::can::OpenCanBus(args.bus_spec);
  const haul::MonotonicClock mono;
  const haul::WallClock wall;
  od::AxisSimPeer peer(*bus, mono, args.axes,
                       [&wall](int64_t, const haul::can::CanFrame& f) { Report(wall, f); });
  std::printf("peer: %zu axes on %s\n", args.axes.size(), args.bus_spec.c_str());
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(args.seconds);
  while (!stop.Requested() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) {
    Play(args, stop);
    std::printf("peer: done\n");
    return haul::Outcome(haul::kExitOk);
  });
}
