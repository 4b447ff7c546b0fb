// haul-natnet-replay: serves a NatNet capture over UDP as Motive would, so that the bridge's
// real network path can be tested (and debugged) without Motive. See --help.
// Exit status: 0 all frames sent, 1 runtime failure or no client came, 2 bad arguments.

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "cli_number.h"
#include "haul/mocap_bridge/natnet_server.h"
#include "haul/mocap_bridge/pcap_udp.h"
#include "haul/mocap_bridge/sources.h"
#include "sources_internal.h"

namespace {

using haul::mocap::NumberOrUsage;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

constexpr const char* kUsage =
    "usage: haul-natnet-replay --pcap FILE [options]\n"
    "\n"
    "Plays the FRAMEOFDATA packets of a NatNet capture, byte for byte at their recorded pace, to\n"
    "every client that sends CONNECT to the command port (and to a multicast group if given).\n"
    "CONNECT is answered with the capture's SERVERINFO, REQUEST_MODELDEF with its MODELDEF.\n"
    "\n"
    "options:\n"
    "  --pcap FILE             the capture (pcap or pcapng)\n"
    "  --bind ADDR             IPv4 address of the command socket (127.0.0.1)\n"
    "  --command-port P        command port (1510)\n"
    "  --data-port P           data port announced in SERVERINFO, multicast port (1511)\n"
    "  --multicast GROUP       also send to GROUP:data-port\n"
    "  --speed X               1 recorded pace (default), 0 as fast as possible\n"
    "  --natnet-version V      for a capture without SERVERINFO (default 4.1)\n"
    "  --wait-client-s S       wait this long for a client before playing (10; 0 with\n"
    "                          --multicast)\n";

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(error.empty() ? stdout : stderr, "%s%s%s",
               error.empty() ? "" : "haul-natnet-replay: ",
               error.empty() ? "" : (error + "\n").c_str(), kUsage);
  std::exit(error.empty() ? 0 : 2);
}

struct Args {
  std::string pcap;
  haul::mocap::NatNetServerOptions server;
  double speed = 1.0;
  std::string natnet_version = "4.1";
  double wait_client_s = 10.0;
};

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") Usage("");
    if (i + 1 >= argc) Usage(flag + ": missing value");
    const std::string v = argv[++i];
    if (flag == "--pcap") {
      a.pcap = v;
    } else if (flag == "--bind") {
      a.server.bind_address = v;
    } else if (flag == "--command-port") {
      a.server.command_port = static_cast<uint16_t>(NumberOrUsage(flag, v, 1, 65535, Usage));
    } else if (flag == "--data-port") {
      a.server.data_port = static_cast<uint16_t>(NumberOrUsage(flag, v, 1, 65535, Usage));
    } else if (flag == "--multicast") {
      a.server.multicast_group = v;
    } else if (flag == "--speed") {
      a.speed = NumberOrUsage(flag, v, 0, 1000, Usage);
    } else if (flag == "--natnet-version") {
      a.natnet_version = v;
    } else if (flag == "--wait-client-s") {
      a.wait_client_s = NumberOrUsage(flag, v, 0, 3600, Usage);
    } else {
      Usage("unknown flag '" + flag + "'");
    }
  }
  if (a.pcap.empty()) Usage("--pcap is required");
  return a;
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

int Play(const Args& args) {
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
  while (!g_stop && server.connects() == 0 && haul::mocap::MonoNowNs() < wait_until) {
    server.Poll(0.05);
  }
  if (server.connects() == 0 && args.server.multicast_group.empty()) {
    std::fprintf(stderr, "haul-natnet-replay: no client connected within %.1f s\n",
                 args.wait_client_s);
    return 1;
  }
  server.Poll(0.2);  // let the client's REQUEST_MODELDEF in before the first frame
  haul::mocap::ReplayPacer pacer(args.speed, [] { return g_stop != 0; });
  size_t sent = 0;
  for (const haul::mocap::UdpDatagram& d : capture.frames) {
    if (!pacer.WaitFor(d.time_ns)) break;
    server.Poll(0);
    if (server.Send(d.payload) > 0) ++sent;
  }
  std::fprintf(stderr, "haul-natnet-replay: sent %zu of %zu frames to %zu unicast clients%s\n",
               sent, capture.frames.size(), server.clients(),
               args.server.multicast_group.empty() ? "" : " and the multicast group");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    return Play(args);
  } catch (const std::invalid_argument& e) {
    Usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haul-natnet-replay: error: %s\n", e.what());
    return 1;
  }
}
