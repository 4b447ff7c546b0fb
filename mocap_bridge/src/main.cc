// haul-mocap-bridge: motion capture (OptiTrack NatNet, or a recording) to MocapFrame on DDS.
// See --help and mocap_bridge/README.md. Exit status: 0 done (a replay ended, or a signal),
// 1 runtime failure (socket, file, DDS), 2 bad arguments or configuration.

#include <cstdint>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "haul/common/clock.h"
#include "haul/common/flags.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "haul/mocap_bridge/frame_mapper.h"
#include "haul/mocap_bridge/latency.h"
#include "haul/mocap_bridge/sources.h"

namespace {

constexpr const char* kSynopsis =
    "[--config TEAM.yaml] [--source SOURCE] [options]\n"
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
    "options:";

constexpr haul::Bound kReplaySpeed{0.0, 1000.0, ""};  // 0: as fast as possible
constexpr haul::Bound kMaxFrames{0.0, 1e12, "frames"};  // 0: no limit

void Log(const std::string& line) { std::fprintf(stderr, "haul-mocap-bridge: %s\n", line.c_str()); }

struct Args {
  std::string config_file;
  std::string source;  // the flags' texts: empty when not given (a flag refuses '')
  bool decode = false;
  double speed = 1.0;
  std::string natnet_version;
  std::string up_axis;
  std::optional<uint32_t> command_port;
  std::optional<uint32_t> data_port;
  long max_frames = 0;
};

// A text into `*out` when `check` finds nothing wrong with it (it returns what is wrong).
haul::Flags::Reader CheckedText(std::string* out, std::string (*check)(const std::string&)) {
  return [out, check](const std::string& v) {
    const std::string error = check(v);
    if (error.empty()) *out = v;
    return error;
  };
}

std::string CheckUpAxis(const std::string& v) {
  haul::mocap::UpAxis up;
  return haul::mocap::FromString(v, &up) ? "" : "expected y or z, got '" + v + "'";
}

std::string CheckNatNetVersion(const std::string& v) {
  try {
    haul::mocap::ParseNatNetVersion(v);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-mocap-bridge", kSynopsis);
  flags
      .Text("--config", "FILE", &a->config_file,
            "team config (required to publish; optional with --decode)")
      .Text("--source", "SOURCE", &a->source, "see above")
      .Switch("--decode", &a->decode,
              "print every decoded frame as one JSON line on stdout instead of\n"
              "publishing: {\"frame_number\", \"timestamp_s\", \"bodies\": [{\"id\",\n"
              "\"name\", \"x\", \"y\", \"z\", \"qx\", \"qy\", \"qz\", \"qw\", "
              "\"error\",\n\"valid\"}]}, values as the mocap system sent them")
      .Number("--speed", "X", &a->speed, kReplaySpeed,
              "replay speed: 1 recorded (default), 4 four times faster, 0 as fast\n"
              "as possible")
      .Custom("--natnet-version", "V", CheckedText(&a->natnet_version, CheckNatNetVersion),
              "auto (from SERVERINFO; default) or 3.1, 4.1, ... for captures\n"
              "without SERVERINFO (overrides mocap.natnet_version)")
      .Custom("--up-axis", "y|z", CheckedText(&a->up_axis, CheckUpAxis),
              "the axis Motive streams as up (overrides mocap.up_axis)")
      .Integer("--command-port", "P", &a->command_port, haul::bounds::kUdpPort,
              "Motive's command port (overrides mocap.command_port)")
      .Integer("--data-port", "P", &a->data_port, haul::bounds::kUdpPort,
              "Motive's data port (overrides mocap.data_port)")
      .Integer("--max-frames", "N", &a->max_frames, kMaxFrames,
              "stop after N frames (0: no limit)")
      .Footer(
          "exit: 0 done (a replay ended, or SIGINT/SIGTERM), 1 runtime failure (socket, file,\n"
          "DDS), 2 bad arguments or configuration\n");
  return flags;
}

// The team config with the command line's overrides applied and checked.
haul::TeamConfig LoadConfig(const Args& args, haul::mocap::SourceSpec* spec,
                            haul::mocap::UpAxis* up) {
  haul::TeamConfig team;
  if (!args.config_file.empty()) team = haul::LoadTeamConfig(args.config_file);
  if (!args.natnet_version.empty()) team.mocap.natnet_version = args.natnet_version;
  if (!args.up_axis.empty()) team.mocap.up_axis = args.up_axis;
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
  *spec = haul::mocap::ParseSourceSpec(args.source.empty() ? team.mocap.source : args.source);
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
    // The packet's arrival on the wall clock: the sources stamp it on the steady clock.
    const int64_t mono_now = mono_.NowNs(), wall_now = wall_.NowNs();
    mapper_.Map(source.frame(), wall_now - (mono_now - source.received_mono_ns()), &message_);
    message_.written_time_ns = wall_.NowNs();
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

void Run(const Args& args, const haul::TeamConfig& team, const haul::mocap::SourceSpec& spec,
         haul::mocap::UpAxis up, const haul::StopSignal& stop) {
  haul::mocap::SourceOptions options;
  options.mocap = team.mocap;
  options.replay_speed = args.speed;
  options.stop_requested = [&stop] { return stop.Requested(); };
  options.log = Log;
  std::unique_ptr<haul::mocap::FrameSource> source = haul::mocap::MakeSource(spec, options);
  std::optional<Publishing> publishing;
  if (!args.decode) publishing.emplace(team, up);
  Log("source " + haul::mocap::ToString(spec) + ", up axis " + haul::mocap::ToString(up));

  using Status = haul::mocap::FrameSource::Status;
  long frames = 0;
  while (!stop.Requested() && (args.max_frames == 0 || frames < args.max_frames)) {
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
}

// The bridge after its flags were read: the config (its errors, the user's to fix, exit 2), then
// the stream until it ends or a stop signal comes.
haul::Outcome Bridge(const Args& args, const haul::StopSignal& stop) {
  if (!args.decode && args.config_file.empty()) {
    throw haul::UsageError("--config is required to publish (or --decode)");
  }
  haul::mocap::SourceSpec spec;
  haul::mocap::UpAxis up = haul::mocap::UpAxis::kY;
  haul::TeamConfig team;
  try {
    team = LoadConfig(args, &spec, &up);
  } catch (const std::exception& e) {  // ConfigError, invalid_argument
    return {haul::kExitUsage, e.what()};
  }
  Run(args, team, spec, up, stop);
  return haul::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv,
                       [&args](const haul::StopSignal& stop) { return Bridge(args, stop); });
}
