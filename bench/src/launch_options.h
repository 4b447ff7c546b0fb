#pragma once
// haul-launch's options: the flag table, where the haul binaries are, which CAN bus, the
// report folder. Internal to haul_launch.

#include <string>

#include "haul/bench/launch.h"
#include "haul/common/flags.h"
#include "haul/common/team_config.h"

namespace haul::bench::internal {

// haul-launch's command line fills the same struct RunTeam takes.
using Options = TeamRun;

// The flag table of haul-launch, reading into `o`.
Flags LaunchFlags(Options* o);

// The executables a run starts.
struct Binaries {
  std::string sim, agent, bridge, planner;
  std::string ros2_base;  // only when a robot has interface ros2
};

// --bin-dir alone when given; else the build tree next to this binary, then next to it
// (installed), then PATH. Throws UsageError for a --bin-dir without it, std::runtime_error
// when it is nowhere.
std::string FindBinary(const Options& o, const std::string& name, const std::string& module);

// "auto": socketcan:vcan0 when the host has vcan0, else a userspace bus of this process.
std::string ChooseBus(const std::string& requested);

// mkdir -p; throws std::runtime_error when `dir` is not a directory afterwards.
void MakeDirs(const std::string& dir);

// The folder this executable is in (/proc/self/exe), "." when it cannot be read: where the
// other haul binaries of a build tree are.
std::string ExeDir();

}  // namespace haul::bench::internal
