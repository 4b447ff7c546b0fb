#pragma once
// haul-launch's inputs besides the truth (haul/bench/truth.h): the timing traces the simulator
// and the agents write. Internal to haul_launch.

#include <array>
#include <string>
#include <vector>

namespace haul::bench {

// The hops from a mocap packet to the CAN frame of a command computed from it, in order, as
// metrics.json's latency_breakdown_ms names them. Each is the difference of two wall-clock
// stamps (robot.idl LatencyStamps): haul-sim sent the packet -> the bridge received it
// (sim_to_bridge) -> wrote the MocapFrame to DDS (bridge) -> the planner's reader took it
// (dds_mocap) -> the tick that used it started (wait_for_tick) -> the tick wrote the command
// (planner_tick) -> the agent received it (dds_command) -> wrote its CAN frame (agent). total is
// their sum: packet sent to CAN frame written.
inline constexpr std::array<const char*, 8> kLatencyHops = {
    "sim_to_bridge", "bridge", "dds_mocap", "wait_for_tick", "planner_tick", "dds_command",
    "agent", "total"};

struct LatencyBreakdown {
  std::vector<double> e2e_ms;  // packet sent -> CAN written, every command traced
  // Per hop of kLatencyHops, in ms, over the commands whose every stamp is known and in order.
  std::array<std::vector<double>, kLatencyHops.size()> hops_ms;
  size_t incomplete = 0;  // commands traced whose stamps were missing or out of order
};

// The agents' traces (haul-agent --trace) joined with the simulator's (haul-sim --mocap-trace:
// frame_number,send_wall_ns) on the frame number: the first command an agent acted on per frame.
LatencyBreakdown ReadLatencyBreakdown(const std::string& mocap_trace,
                                      const std::vector<std::string>& agent_traces);

}  // namespace haul::bench
