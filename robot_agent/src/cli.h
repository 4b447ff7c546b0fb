#pragma once
// haul-agent's command line.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/common/se2.h"

namespace haul::agent {

struct CliOptions {
  bool help = false;
  std::string config_file;
  uint32_t robot_id = 0;
  std::string can_bus;     // overrides the robot's can.interface when not empty
  std::string trace_file;  // --trace: frame_number,can_write_wall_ns per command acted on
  bool dry_run = false;
  bool stop_motors = false;  // --stop-motors: zero speed and idle to both axes, then exit
  bool has_twist = false;
  Twist2 twist;
};

extern const char* const kUsage;

// Parses argv[1..]. Returns an empty string on success, else the error to print before the
// usage (exit status 2), naming the flag and the value: "--robot: expected an integer in
// 1..65535, got 'x'".
std::string ParseCli(const std::vector<std::string>& args, CliOptions* options);

}  // namespace haul::agent
