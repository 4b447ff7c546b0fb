#pragma once
// haul-launch's inputs besides the truth (haul/bench/truth.h): the timing traces the simulator
// and the agents write. Internal to haul_launch.

#include <string>
#include <vector>

namespace haul::bench {

// End-to-end latency: for each mocap frame, from the simulator sending it (mocap trace:
// frame_number,send_wall_ns) to the first CAN frame an agent wrote for a command computed from
// it (agent traces: frame_number,can_write_wall_ns). Returns milliseconds, one per pair found.
std::vector<double> EndToEndLatenciesMs(const std::string& mocap_trace,
                                        const std::vector<std::string>& agent_traces);

}  // namespace haul::bench
