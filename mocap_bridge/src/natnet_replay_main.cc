// haul-natnet-replay: serves a NatNet capture over UDP as Motive would, so that the bridge's
// real network path can be tested (and debugged) without Motive. See --help.
// Exit status: 0 all frames sent, 1 runtime failure or no client came, 2 bad arguments.

#include <cstdio>
#include <stdexcept>
#include <string>

#include "haul/common/process.h"
#include "haul/mocap_bridge/pcap_udp.h"
#include "haul/mocap_bridge/sources.h"
#include "haul/natnet/natnet_server.h"
#include "sources_internal.h"

namespace {

constexpr haul::Bound kReplaySpeed{0.0, 1000.0, ""};  // 0: as fast as possible
constexpr haul::Bound kWaitClientS{0.0, 3600.0, "s"};

struct Args {
  std::string pcap;
  haul::mocap::NatNetServerOptions server;
  double speed = 1.0;
  std::string natnet_version = "4.1";
  double wait_client_s = 10.0;
};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-natnet-replay",
                    "--pcap FILE [options]\n"
                    "\n"
                    "Plays the FRAMEOFDATA packets of a NatNet capture, byte for byte at their "
                    "recorded pace, to\n"
                    "every client that sends CONNECT to the command port (and to a multicast "
                    "group if given).\n"
                    "CONNECT is answered with the capture's SERVERINFO, REQUEST_MODELDEF with its "
                    "MODELDEF.\n"
                    "\n"
                    "options:");
  flags.Text("--pcap", "FILE", &a->pcap, "the capture (pcap or pcapng)")
      .Require()
      .Text("--bind", "ADDR", &a->server.bind_address,
            "IPv4 address of the command socket (127.0.0.1)")
      .Integer("--command-port", "P", &a->server.command_port, haul::bounds::kUdpPort, "command port (1510)")
      .Integer("--data-port", "P", &a->server.data_port, haul::bounds::kUdpPort,
              "data port announced in SERVERINFO, multicast port (1511)")
      .Text("--multicast", "GROUP", &a->server.multicast_group, "also send to GROUP:data-port")
      .Number("--speed", "X", &a->speed, kReplaySpeed,
              "1 recorded pace (default), 0 as fast as possible")
      .Text("--natnet-version", "V", &a->natnet_version,
            "for a capture without SERVERINFO (default 4.1)")
      .Number("--wait-client-s", "S", &a->wait_client_s, kWaitClientS,
              "wait this long for a client before playing (10; 0 with\n--multicast)")
      .Footer("exit: 0 all frames sent, 1 runtime failure or no client came, 2 bad arguments\n");
  return flags;
}

struct Capture {
  haul::mocap::ServerInfo info;
  haul::mocap::ModelDef models;
  std::vector<haul::mocap::UdpDatagram> frames;
};

// The capture's SERVERINFO and MODELDEF (the first of each) and its frames as recorded.
Capture ReadCapture(const std::string& file, const haul::mocap::NatNetVersion& fallback) {
  Capture c;
  c.info.app_name = "haul-natnet-replay";
  c.info.natnet_version = fallback;
  haul::mocap::PcapUdpReader reader(file);
  haul::mocap::UdpDatagram d;
  haul::mocap::NatNetPacket p;
  bool have_info = false, have_models = false;
  while (reader.Next(&d)) {
    if (d.payload.size() < 2) continue;
    const uint16_t id = static_cast<uint16_t>(d.payload[0] | (d.payload[1] << 8));
    if (id == 7) {
      c.frames.push_back(d);
      continue;
    }
    const auto s = haul::mocap::DecodeNatNetPacket(d.payload.data(), d.payload.size(),
                                                   c.info.natnet_version, &p);
    if (!s.ok()) continue;
    if (p.message == haul::mocap::NatNetMessage::kServerInfo && !have_info) {
      c.info = p.server_info;
      have_info = true;
    } else if (p.message == haul::mocap::NatNetMessage::kModelDef && !have_models) {
      c.models = p.model_def;
      have_models = true;
    }
  }
  return c;
}

haul::Outcome Play(const Args& args, const haul::StopSignal& stop) {
  const Capture capture =
      ReadCapture(args.pcap, haul::mocap::ParseNatNetVersion(args.natnet_version));
  haul::mocap::NatNetServerOptions options = args.server;
  options.server_info = capture.info;
  options.model_def = capture.models;
  haul::mocap::NatNetServer server(options);
  std::fprintf(stderr, "haul-natnet-replay: %zu frames, NatNet %s, %zu rigid bodies named\n",
               capture.frames.size(), capture.info.natnet_version.ToString().c_str(),
               capture.models.rigid_bodies.size());
  const int64_t wait_until =
      haul::mocap::MonoNowNs() + static_cast<int64_t>(args.wait_client_s * 1e9);
  while (!stop.Requested() && server.connects() == 0 && haul::mocap::MonoNowNs() < wait_until) {
    server.Poll(0.05);
  }
  if (server.connects() == 0 && args.server.multicast_group.empty()) {
    char why[64];
    std::snprintf(why, sizeof(why), "no client connected within %.1f s", args.wait_client_s);
    return {haul::kExitRuntime, why};
  }
  server.Poll(0.2);  // let the client's REQUEST_MODELDEF in before the first frame
  haul::mocap::ReplayPacer pacer(args.speed, [&stop] { return stop.Requested(); });
  size_t sent = 0;
  for (const haul::mocap::UdpDatagram& d : capture.frames) {
    if (!pacer.WaitFor(d.time_ns)) break;
    server.Poll(0);
    if (server.Send(d.payload) > 0) ++sent;
  }
  std::fprintf(stderr, "haul-natnet-replay: sent %zu of %zu frames to %zu unicast clients%s\n",
               sent, capture.frames.size(), server.clients(),
               args.server.multicast_group.empty() ? "" : " and the multicast group");
  return haul::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) -> haul::Outcome {
    try {
      return Play(args, stop);
    } catch (const std::invalid_argument& e) {  // --natnet-version, --bind, --multicast
      throw haul::UsageError(e.what());
    }
  });
}
