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
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include "haul/mocap_bridge/natnet_encoder.h"
#include "haul/mocap_bridge/pcap_udp.h"
#include "haul/mocap_bridge/sources.h"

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

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "haul-mocap-make-capture: %s\nusage: haul-mocap-make-capture --out FILE "
               "[--frames N] [--natnet-version V] [--command-port P] [--data-port P]\n",
               error.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  int frames = 60;
  std::string version_text = "4.1";
  int command_port = 1510, data_port = 1511;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--out") {
      out = value;
    } else if (flag == "--frames") {
      frames = std::atoi(value.c_str());
    } else if (flag == "--natnet-version") {
      version_text = value;
    } else if (flag == "--command-port") {
      command_port = std::atoi(value.c_str());
    } else if (flag == "--data-port") {
      data_port = std::atoi(value.c_str());
    } else if (flag == "--fuzz-seeds") {
      try {
        WriteSeeds(value);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "haul-mocap-make-capture: error: %s\n", e.what());
        return 1;
      }
      return 0;
    } else {
      Usage("unknown flag '" + flag + "'");
    }
  }
  if (out.empty() || frames < 1 || argc % 2 == 0) Usage("--out FILE is required");
  try {
    WriteCapture(out, frames, m::ParseNatNetVersion(version_text), command_port, data_port);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haul-mocap-make-capture: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
