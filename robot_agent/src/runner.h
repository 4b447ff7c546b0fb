#pragma once
// The haul-agent process around haul::agent::Agent: team file, bus, DDS, a CAN reader thread,
// the control loop and systemd notifications.

#include <ostream>

#include "cli.h"
#include "haul/common/process.h"

namespace haul::agent {

// Runs until `stop` receives SIGINT or SIGTERM. Returns the exit status.
int RunAgentProcess(const CliOptions& options, const haul::StopSignal& stop);

// --dry-run: prints the steady-state frames for options.twist in candump log format.
int RunDryRun(const CliOptions& options, std::ostream& out, std::ostream& err);

// --stop-motors: sends Agent::StopFrames three times, 20 ms apart, on the robot's bus; no DDS.
// 0 when every frame was queued, 1 when the bus could not be opened or refused frames, 2 on a
// bad team file or robot id.
int RunStopMotors(const CliOptions& options, std::ostream& out, std::ostream& err);

}  // namespace haul::agent
