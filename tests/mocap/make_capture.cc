// haul-mocap-make-capture: writes a NatNet capture for the mocap tests, a real pcap file
// (libpcap's pcap_dump, Ethernet / IPv4 / UDP headers) holding the server's SERVERINFO and
// MODELDEF replies and `--frames` frames at 120 Hz, all built with the library's encoder.
//
//   haul-mocap-make-capture --out FILE [--frames N] [--natnet-version 4.1|3.1]
//                           [--command-port 1510] [--data-port 1511]
//   haul-mocap-make-capture --fuzz-seeds DIR
//
// --fuzz-seeds writes the fuzzer's seed corpus instead: one file per packet, its first byte
// the version selector of tests/mocap/natnet_fuzz.cc (0 none, 2: 3.1, 3: 4.0, 4: 4.1).
//
// The bodies, in Motive's Y-up frame, for frame k (frame_number 1000 + k, timestamp k/120 s):
//   id 1 "payload": position (1 + 0.01 k, 0.25, -2), turned 0.01 k rad about +Y, tracked
//   id 2 "robot1":  position (2, 0.1, -1), identity, tracked
//   id 3 "robot2":  position (-1, 0.1, 3), identity, tracked except when k % 10 == 5 (then its
//                   pose fields still hold (9, 9, 9): a stale pose that must not be published)
//   id 9 "chair":   position (5, 0, 5), tracked; not in the test's team config
// The pose values are what tests/mocap/mocap_replay_test.sh expects on DDS.

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "haul/common/process.h"
#include "haul/mocap_bridge/pcap_udp.h"
#include "haul/mocap_bridge/sources.h"
#include "haul/natnet/natnet_encoder.h"

namespace {

namespace m = haul::mocap;

m::RigidBodyPose Body(int32_t id, float x, float y, float z, float yaw_rad, bool tracked) {
  m::RigidBodyPose b;
  b.id = id;
  b.x = x;
  b.y = y;
  b.z = z;
  b.qy = std::sin(yaw_rad / 2.0f);
  b.qw = std::cos(yaw_rad / 2.0f);
  b.mean_error_m = 0.0005f;
  b.params = tracked ? 1 : 0;
  return b;
}

m::FrameOfData Frame(int k) {
  m::FrameOfData f;
  f.frame_number = 1000 + k;
  const float t = static_cast<float>(k);
  f.rigid_bodies = {
      Body(1, 1.0f + 0.01f * t, 0.25f, -2.0f, 0.01f * t, true),
      Body(2, 2.0f, 0.1f, -1.0f, 0.0f, true),
      k % 10 == 5 ? Body(3, 9.0f, 9.0f, 9.0f, 0.0f, false) : Body(3, -1.0f, 0.1f, 3.0f, 0.0f, true),
      Body(9, 5.0f, 0.0f, 5.0f, 0.0f, true)};
  f.timestamp_s = k / 120.0;
  f.camera_mid_exposure_ticks = 1000000u + static_cast<uint64_t>(k) * 8333u;  // 1 MHz clock
  f.camera_data_received_ticks = f.camera_mid_exposure_ticks + 2000;
  f.transmit_ticks = f.camera_mid_exposure_ticks + 3000;  // 3 ms capture latency
  return f;
}

m::ServerInfo MakeServerInfo(const m::NatNetVersion& version, int data_port) {
  m::ServerInfo info;
  info.app_name = "Motive";
  info.app_version = {3, 1, 0, 0};
  info.natnet_version = version;
  info.has_connection_info = true;
  info.clock_frequency_hz = 1000000;
  info.data_port = static_cast<uint16_t>(data_port);
  return info;
}

m::ModelDef MakeModelDef() {
  m::ModelDef models;
  models.rigid_bodies = {
      {"payload", 1, -1, {}}, {"robot1", 2, -1, {}}, {"robot2", 3, -1, {}}, {"chair", 9, -1, {}}};
  return models;
}

void WriteSeed(const std::string& path, uint8_t selector, const std::vector<uint8_t>& packet) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error(path + ": cannot create");
  std::fputc(selector, f);
  std::fwrite(packet.data(), 1, packet.size(), f);
  std::fclose(f);
}

void WriteSeeds(const std::string& dir) {
  const std::pair<uint8_t, m::NatNetVersion> versions[] = {
      {2, {3, 1, 0, 0}}, {3, {4, 0, 0, 0}}, {4, {4, 1, 0, 0}}};
  for (const auto& [selector, v] : versions) {
    const std::string tag = dir + "/v" + std::to_string(v.major) + std::to_string(v.minor);
    WriteSeed(tag + "_frame0", selector, m::EncodeFrameOfData(Frame(0), v));
    WriteSeed(tag + "_frame5", selector, m::EncodeFrameOfData(Frame(5), v));
    WriteSeed(tag + "_empty", selector, m::EncodeFrameOfData(m::FrameOfData{}, v));
    WriteSeed(tag + "_modeldef", selector, m::EncodeModelDef(MakeModelDef(), v));
    WriteSeed(tag + "_serverinfo", 0, m::EncodeServerInfo(MakeServerInfo(v, 1511)));
  }
  WriteSeed(dir + "/keepalive", 0, m::EncodeEmpty(m::NatNetMessage::kKeepAlive));
}

// SERVERINFO and MODELDEF as the server's replies, a datagram of unrelated traffic, then the
// frames at 120 Hz.
void WriteCapture(const std::string& out, int frames, const m::NatNetVersion& version,
                  int command_port, int data_port) {
  m::PcapUdpWriter writer(out);
  const uint32_t server = 0x0A000001, client = 0x0A000002;  // 10.0.0.1 -> 10.0.0.2
  const int64_t t0 = 1700000000LL * 1000000000LL;
  auto write = [&](int64_t t, uint16_t src, uint16_t dst, std::vector<uint8_t> payload) {
    writer.Write({t, server, client, src, dst, std::move(payload)});
  };
  const auto cmd = static_cast<uint16_t>(command_port);
  const auto data = static_cast<uint16_t>(data_port);
  write(t0, cmd, data, m::EncodeServerInfo(MakeServerInfo(version, data_port)));
  write(t0 + 1000000, cmd, data, m::EncodeModelDef(MakeModelDef(), version));
  write(t0 + 1500000, 40000, 40001, {1, 2, 3});  // unrelated traffic: skipped by the replay
  for (int k = 0; k < frames; ++k) {
    write(t0 + 2000000 + k * 8333333LL, data, data, m::EncodeFrameOfData(Frame(k), version));
  }
}

constexpr haul::Bound kFrames{1.0, 1e9, "frames"};

struct Args {
  std::string out;
  std::string fuzz_seeds;
  int frames = 60;
  std::string version_text = "4.1";
  int command_port = 1510;
  int data_port = 1511;
};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-mocap-make-capture",
                    "--out FILE [--frames N] [--natnet-version V] [--command-port P] "
                    "[--data-port P]\n"
                    "       haul-mocap-make-capture --fuzz-seeds DIR");
  flags.Text("--out", "FILE", &a->out, "the pcap file to write")
      .Integer("--frames", "N", &a->frames, kFrames, "frames at 120 Hz (default 60)")
      .Text("--natnet-version", "V", &a->version_text, "4.1 (default) or 3.1")
      .Integer("--command-port", "P", &a->command_port, haul::bounds::kUdpPort, "the server's port (default 1510)")
      .Integer("--data-port", "P", &a->data_port, haul::bounds::kUdpPort, "the frames' port (default 1511)")
      .Text("--fuzz-seeds", "DIR", &a->fuzz_seeds,
            "write the fuzzer's seed corpus into DIR instead of a capture")
      .Footer("exit: 0 written, 1 could not write, 2 bad arguments\n");
  return flags;
}

haul::Outcome Write(const Args& args) {
  if (!args.fuzz_seeds.empty()) {
    WriteSeeds(args.fuzz_seeds);
    return haul::kExitOk;
  }
  if (args.out.empty()) throw haul::UsageError("--out FILE is required");
  WriteCapture(args.out, args.frames, m::ParseNatNetVersion(args.version_text), args.command_port,
               args.data_port);
  return haul::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal&) { return Write(args); });
}
