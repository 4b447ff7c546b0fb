// haul-mocap-bridge: motion capture (OptiTrack NatNet, or a recording) to MocapFrame on DDS.
// See --help and mocap_bridge/README.md. Exit status: 0 done (a replay ended, or a signal),
// 1 runtime failure (socket, file, DDS), 2 bad arguments or configuration.

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli_number.h"
#include "haul/common/clock.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "haul/mocap_bridge/frame_mapper.h"
#include "haul/mocap_bridge/latency.h"
#include "haul/mocap_bridge/sources.h"

namespace {

using haul::mocap::NumberOrUsage;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

constexpr const char* kUsage =
    "usage: haul-mocap-bridge [--config TEAM.yaml] [--source SOURCE] [options]\n"
    "\n"
    "Reads a motion-capture stream and publishes haul/mocap_frame (MocapFrame) on DDS, one body\n"
    "per payload.mocap_body and robots[].mocap_body of the team config, in haul's z-up frame.\n"
    "\n"
    "sources (default: mocap.source of the team config, else natnet:multicast):\n"
    "  natnet:multicast        Motive's multicast stream (mocap.multicast_group, data_port)\n"
    "  natnet:unicast[:HOST]   unicast from Motive at HOST (default mocap.server_address):\n"
    "                          CONNECT and keep-alives to HOST:command_port, frames received on\n"
    "                          mocap.local_address:data_port\n"
    "  pcap:FILE               replay a capture (pcap or pcapng) of a NatNet stream\n"
    "  csv:FILE                replay poses; header\n"
    "                          frame_number,timestamp_s,id,name,x,y,z,qx,qy,qz,qw,error,valid\n"
    "\n"
    "options:\n"
    "  --config FILE           team config (required to publish; optional with --decode)\n"
    "  --source SOURCE         see above\n"
    "  --decode                print every decoded frame as one JSON line on stdout instead of\n"
    "                          publishing: {\"frame_number\", \"timestamp_s\", \"bodies\": "
    "[{\"id\",\n"
    "                          \"name\", \"x\", \"y\", \"z\", \"qx\", \"qy\", \"qz\", \"qw\", "
    "\"error\",\n"
    "                          \"valid\"}]}, values as the mocap system sent them\n"
    "  --speed X               replay speed: 1 recorded (default), 4 four times faster, 0 as fast\n"
    "                          as possible\n"
    "  --natnet-version V      auto (from SERVERINFO; default) or 3.1, 4.1, ... for captures\n"
    "                          without SERVERINFO (overrides mocap.natnet_version)\n"
    "  --up-axis y|z           the axis Motive streams as up (overrides mocap.up_axis)\n"
    "  --command-port P        Motive's command port (overrides mocap.command_port)\n"
    "  --data-port P           Motive's data port (overrides mocap.data_port)\n"
    "  --max-frames N          stop after N frames (0: no limit)\n"
    "  --help                  this text\n";

[[noreturn]] void Usage(const std::string& error) {
  if (error.empty()) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  std::fprintf(stderr, "haul-mocap-bridge: %s\n%s", error.c_str(), kUsage);
  std::exit(2);
}

void Log(const std::string& line) { std::fprintf(stderr, "haul-mocap-bridge: %s\n", line.c_str()); }

struct Args {
  std::string config_file;
  std::optional<std::string> source;
  bool decode = false;
  double speed = 1.0;
  std::optional<std::string> natnet_version;
  std::optional<std::string> up_axis;
  std::optional<uint32_t> command_port;
  std::optional<uint32_t> data_port;
  long max_frames = 0;
};

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") Usage("");
    if (flag == "--decode") {
      a.decode = true;
      continue;
    }
    const bool known = flag == "--config" || flag == "--source" || flag == "--speed" ||
                       flag == "--natnet-version" || flag == "--up-axis" ||
                       flag == "--max-frames" || flag == "--command-port" || flag == "--data-port";
    if (!known) Usage("unknown flag '" + flag + "'");
    if (i + 1 >= argc) Usage(flag + ": missing value");
    const std::string value = argv[++i];
    if (flag == "--config") a.config_file = value;
    if (flag == "--source") a.source = value;
    if (flag == "--speed") a.speed = NumberOrUsage(flag, value, 0.0, 1000.0, Usage);
    if (flag == "--natnet-version") a.natnet_version = value;
    if (flag == "--up-axis") a.up_axis = value;
    if (flag == "--command-port") {
      a.command_port = static_cast<uint32_t>(NumberOrUsage(flag, value, 1, 65535, Usage));
    }
    if (flag == "--data-port") {
      a.data_port = static_cast<uint32_t>(NumberOrUsage(flag, value, 1, 65535, Usage));
    }
    if (flag == "--max-frames")
      a.max_frames = static_cast<long>(NumberOrUsage(flag, value, 0, 1e12, Usage));
  }
  if (!a.decode && a.config_file.empty()) Usage("--config is required to publish (or --decode)");
  return a;
}

// The team config with the command line's overrides applied and checked.
haul::TeamConfig LoadConfig(const Args& args, haul::mocap::SourceSpec* spec,
                            haul::mocap::UpAxis* up) {
  haul::TeamConfig team;
  if (!args.config_file.empty()) team = haul::LoadTeamConfig(args.config_file);
  if (args.natnet_version) {
    try {
      haul::mocap::ParseNatNetVersion(*args.natnet_version);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--natnet-version: ") + e.what());
    }
    team.mocap.natnet_version = *args.natnet_version;
  }
  if (args.up_axis) team.mocap.up_axis = *args.up_axis;
  if (args.command_port) team.mocap.command_port = *args.command_port;
  if (args.data_port) team.mocap.data_port = *args.data_port;
  if (team.mocap.command_port == team.mocap.data_port) {
    throw std::invalid_argument(
        "--command-port and --data-port: expected two different ports, "
        "both are " +
        std::to_string(team.mocap.data_port));
  }
  if (!haul::mocap::FromString(team.mocap.up_axis, up)) {
    throw std::invalid_argument("--up-axis: expected y or z, got '" + team.mocap.up_axis + "'");
  }
  *spec = haul::mocap::ParseSourceSpec(args.source.value_or(team.mocap.source));
  return team;
}

// The publishing side: the config's bodies as MocapFrame on DDS, and what it counted.
class Publishing {
 public:
  Publishing(const haul::TeamConfig& team, haul::mocap::UpAxis up)
      : participant_(
            haul::ParticipantOptionsFor(team, haul::dds::kBridgeRole, "haul-mocap-bridge")),
        publisher_(participant_),
        mapper_(team, {up, Log}) {
    Log("mocap frame writer QoS: " + publisher_.QosSummary() + "; " +
        participant_.SecuritySummary());
  }

  void Publish(const haul::mocap::FrameSource& source) {
    ++frames_;
    if (!source.frame().names_known) {
      if (unnamed_frames_++ == 0) Log("waiting for MODELDEF (the rigid-body names) to publish");
      return;
    }
    mapper_.Map(source.frame(), wall_.NowNs(), &message_);
    if (!publisher_.Publish(message_)) Log("DDS refused frame " + std::to_string(frames_));
    latency_.Add(mono_.NowNs() - source.received_mono_ns());
  }

  void Report() const {
    Log("published " + std::to_string(frames_ - unnamed_frames_) + " frames (" +
        std::to_string(unnamed_frames_) + " before MODELDEF not published); " +
        std::to_string(mapper_.invalid_bodies()) + " bodies flagged invalid, " +
        std::to_string(mapper_.ignored_bodies()) + " ignored (not in the config)");
    Log("latency packet received to DDS write: " + latency_.Summary());
  }

 private:
  haul::dds::Participant participant_;
  haul::msg::Publisher<haul::msg::MocapFrame> publisher_;
  haul::mocap::FrameMapper mapper_;
  haul::WallClock wall_;
  haul::MonotonicClock mono_;  // the sources stamp receptions with the same steady clock
  haul::mocap::LatencySamples latency_;
  haul::msg::MocapFrame message_;
  long frames_ = 0;
  long unnamed_frames_ = 0;  // received before the names were known: not published
};

int Run(const Args& args, const haul::TeamConfig& team, const haul::mocap::SourceSpec& spec,
        haul::mocap::UpAxis up) {
  haul::mocap::SourceOptions options;
  options.mocap = team.mocap;
  options.replay_speed = args.speed;
  options.stop_requested = [] { return g_stop != 0; };
  options.log = Log;
  std::unique_ptr<haul::mocap::FrameSource> source = haul::mocap::MakeSource(spec, options);
  std::optional<Publishing> publishing;
  if (!args.decode) publishing.emplace(team, up);
  Log("source " + haul::mocap::ToString(spec) + ", up axis " + haul::mocap::ToString(up));

  using Status = haul::mocap::FrameSource::Status;
  long frames = 0;
  while (!g_stop && (args.max_frames == 0 || frames < args.max_frames)) {
    const Status status = source->Next(0.2);
    if (status == Status::kTimeout) continue;
    if (status != Status::kFrame) break;
    ++frames;
    if (publishing) {
      publishing->Publish(*source);
    } else {
      std::printf("%s\n", haul::mocap::ToJsonLine(source->frame()).c_str());
    }
  }
  std::fflush(stdout);
  Log("source: " + source->Stats());
  if (publishing) publishing->Report();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  haul::mocap::SourceSpec spec;
  haul::mocap::UpAxis up = haul::mocap::UpAxis::kY;
  haul::TeamConfig team;
  try {
    team = LoadConfig(args, &spec, &up);
  } catch (const std::exception& e) {  // ConfigError, invalid_argument: the user's to fix
    std::fprintf(stderr, "haul-mocap-bridge: %s\n", e.what());
    return 2;
  }
  try {
    return Run(args, team, spec, up);
  } catch (const std::exception& e) {
    Log(std::string("error: ") + e.what());
    return 1;
  }
}
