#pragma once
// haul-agent's command line.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/common/flags.h"
#include "haul/common/se2.h"

namespace haul::agent {

struct CliOptions {
  std::string config_file;
  uint32_t robot_id = 0;
  std::string can_bus;     // overrides the robot's can.interface when not empty
  std::string trace_file;  // --trace: frame_number,can_write_wall_ns per command acted on
  std::string counters_file;  // --counters: the agent's and the bus's counters at exit (JSON)
  bool dry_run = false;
  bool stop_motors = false;  // --stop-motors: zero speed and idle to both axes, then exit
  bool has_twist = false;
  Twist2 twist;
};

// haul-agent's flag table, reading into `options` (which must outlive it); its Usage() is the
// --help text.
haul::Flags MakeCliFlags(CliOptions* options);

// What the table cannot check alone, the flags that go together or exclude each other: throws
// haul::UsageError ("--dry-run and --twist go together").
void CheckCli(const CliOptions& options);

// Parses argv[1..] as haul-agent does (MakeCliFlags, then CheckCli). False on --help (nothing
// is checked then); throws haul::UsageError (exit status 2) naming the flag and the value:
// "--robot: expected a whole number in 1..65535, got 'x'".
bool ParseCli(const std::vector<std::string>& args, CliOptions* options);

}  // namespace haul::agent
