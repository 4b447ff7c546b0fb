#include "cli.h"

#include <limits>

namespace haul::agent {

namespace {

// --twist takes any finite numbers: the agent's limits (max_linear_mps, ...) are the team
// file's, and the dry run names them.
constexpr haul::Bound kTwistComponent{-std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::max(), ""};

std::string ReadTwist(const std::string& value, CliOptions* o) {
  const size_t comma = value.find(',');
  std::string ignored;
  if (comma == std::string::npos ||
      !haul::ParseBounded(value.substr(0, comma), kTwistComponent, &o->twist.linear_mps,
                          &ignored) ||
      !haul::ParseBounded(value.substr(comma + 1), kTwistComponent, &o->twist.angular_radps,
                          &ignored)) {
    return "expected V_MPS,W_RADPS (two finite numbers), got '" + value + "'";
  }
  o->has_twist = true;
  return "";
}

}  // namespace

haul::Flags MakeCliFlags(CliOptions* o) {
  haul::Flags flags("haul-agent",
                    "--config FILE --robot ID [--can BUS] [--trace FILE] [--counters FILE]\n"
                    "       haul-agent --config FILE --robot ID [--can BUS] --dry-run "
                    "--twist V_MPS,W_RADPS\n"
                    "       haul-agent --config FILE --robot ID [--can BUS] --stop-motors\n"
                    "\n"
                    "Drives robot ID's two motor controllers from its RobotCommand topic and "
                    "publishes its\n"
                    "RobotStatus (see robot_agent/README.md).");
  flags.Text("--config", "FILE", &o->config_file, "team file (deploy/config/team.yaml)")
      .Require()
      .Integer("--robot", "ID", &o->robot_id, haul::bounds::kRobotId,
               "this robot's id in the team file")
      .Require()
      .Text("--can", "BUS", &o->can_bus,
            "CAN bus instead of the robot's can.interface: IFACE or socketcan:IFACE\n"
            "(SocketCAN), unixbus:NAME (userspace bus between processes on one host)")
      .Text("--trace", "FILE", &o->trace_file,
            "at exit, write a CSV row for every command acted on: the mocap frame it came\n"
            "from, the wall ns its CAN frames were written, then the command's latency\n"
            "stamps (robot.idl LatencyStamps) and when it reached this agent")
      .Text("--counters", "FILE", &o->counters_file,
            "at exit, write the agent's counters (commands, frames heard, foreign frames,\n"
            "error frames) and the bus's (sent, queue full, received) as one JSON object")
      .Switch("--dry-run", &o->dry_run,
              "print, in candump log format, the frames sent in steady state for the\n"
              "twist of --twist, without opening any bus or DDS; then exit")
      .Custom(
          "--twist", "V_MPS,W_RADPS", [o](const std::string& v) { return ReadTwist(v, o); },
          "the dry run's twist: V m/s, W rad/s")
      .Switch("--stop-motors", &o->stop_motors,
              "send zero speed then idle to both motor controllers (three times, 20 ms\n"
              "apart) and exit, without DDS: systemd's ExecStopPost=, which stops the\n"
              "motors even when the agent crashed")
      .Footer(
          "Exit status: 0 after SIGINT/SIGTERM, 1 on a runtime failure (bus, DDS, controllers "
          "not\nstarting), 2 on bad arguments or a bad team file.\n");
  return flags;
}

void CheckCli(const CliOptions& o) {
  if (o.dry_run != o.has_twist) throw haul::UsageError("--dry-run and --twist go together");
  if (o.stop_motors && o.dry_run) {
    throw haul::UsageError("--stop-motors and --dry-run exclude each other");
  }
}

bool ParseCli(const std::vector<std::string>& args, CliOptions* options) {
  if (!MakeCliFlags(options).Parse(args)) return false;
  CheckCli(*options);
  return true;
}

}  // namespace haul::agent
