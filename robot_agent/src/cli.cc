#include "cli.h"

#include <cmath>
#include <cstdlib>

namespace haul::agent {

const char* const kUsage =
    "usage: haul-agent --config FILE --robot ID [--can BUS] [--trace FILE]\n"
    "       haul-agent --config FILE --robot ID [--can BUS] --dry-run --twist V_MPS,W_RADPS\n"
    "       haul-agent --config FILE --robot ID [--can BUS] --stop-motors\n"
    "\n"
    "Drives robot ID's two motor controllers from its RobotCommand topic and publishes its\n"
    "RobotStatus (see robot_agent/README.md).\n"
    "  --config FILE   team file (deploy/config/team.yaml)\n"
    "  --robot ID      this robot's id in the team file\n"
    "  --can BUS       CAN bus instead of the robot's can.interface: IFACE or socketcan:IFACE\n"
    "                  (SocketCAN), unixbus:NAME (userspace bus between processes on one host)\n"
    "  --trace FILE    at exit, write frame_number,can_write_wall_ns for every command acted on\n"
    "                  (the mocap frame it came from, when its CAN frames were written)\n"
    "  --dry-run       print, in candump log format, the frames sent in steady state for\n"
    "  --twist V,W     the twist V m/s, W rad/s, without opening any bus or DDS; then exit\n"
    "  --stop-motors   send zero speed then idle to both motor controllers (three times, 20 ms\n"
    "                  apart) and exit, without DDS: systemd's ExecStopPost=, which stops the\n"
    "                  motors even when the agent crashed\n"
    "  --help          this text\n"
    "Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure (bus, DDS, controllers not\n"
    "starting), 2 on bad arguments or a bad team file.\n";

namespace {

bool ParseDouble(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(*value);
}

std::string ParseTwist(const std::string& value, Twist2* twist) {
  const size_t comma = value.find(',');
  if (comma == std::string::npos || !ParseDouble(value.substr(0, comma), &twist->linear_mps) ||
      !ParseDouble(value.substr(comma + 1), &twist->angular_radps)) {
    return "--twist: expected V_MPS,W_RADPS (two finite numbers), got '" + value + "'";
  }
  return "";
}

}  // namespace

std::string ParseCli(const std::vector<std::string>& args, CliOptions* o) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--help" || flag == "-h") {
      o->help = true;
      return "";
    }
    if (flag == "--dry-run") {
      o->dry_run = true;
      continue;
    }
    if (flag == "--stop-motors") {
      o->stop_motors = true;
      continue;
    }
    if (flag != "--config" && flag != "--robot" && flag != "--can" && flag != "--twist" &&
        flag != "--trace") {
      return "unknown flag '" + flag + "'";
    }
    if (i + 1 >= args.size()) return flag + ": missing value";
    const std::string& value = args[++i];
    if (flag == "--config") {
      o->config_file = value;
    } else if (flag == "--robot") {
      char* end = nullptr;
      const long id = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || id < 1 || id > 65535) {
        return "--robot: expected an integer in 1..65535, got '" + value + "'";
      }
      o->robot_id = static_cast<uint32_t>(id);
    } else if (flag == "--trace") {
      if (value.empty()) return "--trace: expected a file name, got ''";
      o->trace_file = value;
    } else if (flag == "--can") {
      if (value.empty()) return "--can: expected a bus name, got ''";
      o->can_bus = value;
    } else {
      const std::string error = ParseTwist(value, &o->twist);
      if (!error.empty()) return error;
      o->has_twist = true;
    }
  }
  if (o->config_file.empty()) return "--config is required";
  if (o->robot_id == 0) return "--robot is required";
  if (o->dry_run != o->has_twist) return "--dry-run and --twist go together";
  if (o->stop_motors && o->dry_run) return "--stop-motors and --dry-run exclude each other";
  return "";
}

}  // namespace haul::agent
