// haul-mocap-bench: prints the bridge's speed figures (a benchmark, not a test).
//   1. decoder: frames per second for a FRAMEOFDATA of 10 rigid bodies, NatNet 3.1 and 4.1;
//   2. latency: the bridge's own path from packet received (just after recvfrom) to DDS write
//      returned, over real UDP on 127.0.0.1 at 240 Hz, with a subscriber in a child process.
//
//   haul-mocap-bench [--profiles FILE] [--seconds S] [--port P]

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "haul/common/assert.h"
#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/idl/topics.h"
#include "haul/mocap_bridge/frame_mapper.h"
#include "haul/mocap_bridge/latency.h"
#include "haul/mocap_bridge/natnet_session.h"
#include "haul/mocap_bridge/sources.h"
#include "haul/natnet/natnet_encoder.h"
#include "haul/natnet/natnet_server.h"

namespace {

namespace m = haul::mocap;

m::FrameOfData TenBodies(int32_t frame_number) {
  m::FrameOfData f;
  f.frame_number = frame_number;
  for (int i = 0; i < 10; ++i) {
    m::RigidBodyPose b;
    b.id = i + 1;
    b.x = 0.1f * static_cast<float>(i);
    b.y = 0.2f;
    b.z = -0.3f * static_cast<float>(frame_number % 100);
    b.qy = 0.38268343f;
    b.qw = 0.92387953f;
    b.mean_error_m = 0.0004f;
    b.params = 1;
    f.rigid_bodies.push_back(b);
  }
  f.timestamp_s = frame_number / 240.0;
  return f;
}

m::ModelDef TenNames() {
  m::ModelDef d;
  d.rigid_bodies.push_back({"payload", 1, -1, {}});
  for (int i = 2; i <= 10; ++i)
    d.rigid_bodies.push_back({"robot" + std::to_string(i - 1), i, -1, {}});
  return d;
}

haul::TeamConfig Team(const std::string& profiles, uint32_t domain, uint16_t port) {
  std::string yaml = "payload: {mocap_body: payload}\ndds: {domain_id: " + std::to_string(domain) +
                     ", profiles_file: '" + profiles + "'}\nmocap: {local_address: 127.0.0.1, " +
                     "command_port: " + std::to_string(port) +
                     ", data_port: " + std::to_string(port + 1) + "}\nrobots:\n";
  for (int i = 1; i <= 9; ++i) {
    yaml += "  - {id: " + std::to_string(i) + ", mocap_body: robot" + std::to_string(i) +
            ", formation: auto, can: {left_node_id: " + std::to_string(2 * i) +
            ", right_node_id: " + std::to_string(2 * i + 1) + "}}\n";
  }
  yaml += "planner: {goal: [1, 1, 0]}\n";
  return haul::ParseTeamConfig(yaml, "bench-team.yaml");
}

void BenchDecoder(const m::NatNetVersion& v) {
  const std::vector<uint8_t> packet = m::EncodeFrameOfData(TenBodies(1), v);
  m::NatNetPacket p;
  const auto start = std::chrono::steady_clock::now();
  long n = 0;
  double elapsed_s = 0;
  do {
    for (int i = 0; i < 10000; ++i) {
      HAUL_ASSERT(m::DecodeNatNetPacket(packet.data(), packet.size(), v, &p).ok(),
                  "the decoder reads back the frame the encoder wrote");
    }
    n += 10000;
    elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (elapsed_s < 1.0);
  std::printf("decoder NatNet %s, 10 rigid bodies, %zu bytes: %.2f M frames/s (%.0f ns/frame)\n",
              v.ToString().c_str(), packet.size(), n / elapsed_s * 1e-6, elapsed_s / n * 1e9);
}

void BenchSessionAndMapper(const haul::TeamConfig& team) {
  const m::NatNetVersion v{4, 1, 0, 0};
  m::NatNetSession session(v);
  const std::vector<uint8_t> names = m::EncodeModelDef(TenNames(), v);
  session.Accept(names.data(), names.size());
  const std::vector<uint8_t> packet = m::EncodeFrameOfData(TenBodies(1), v);
  m::FrameMapper mapper(team, {m::UpAxis::kY, nullptr});
  haul::msg::MocapFrame out;
  const auto start = std::chrono::steady_clock::now();
  const long n = 200000;
  for (long i = 0; i < n; ++i) {
    session.Accept(packet.data(), packet.size());
    mapper.Map(session.frame(), i, &out);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("session + mapper (decode, names, z-up conversion, MocapFrame): %.0f ns/frame\n",
              s / n * 1e9);
}

// The child: a subscriber that only counts, until killed.
[[noreturn]] void RunSubscriber(const haul::TeamConfig& team) {
  haul::dds::Participant participant(
      haul::ParticipantOptionsFor(team, haul::dds::kMonitorRole, "bench-listener"));
  std::atomic<long> n{0};
  haul::msg::Subscriber<haul::msg::MocapFrame> sub(participant,
                                                   [&](const haul::msg::MocapFrame&) { ++n; });
  for (int i = 0; i < 600; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::_Exit(0);
}

// Motive's part: frames of 10 bodies at 240 Hz to every client, until `done`.
void ServeFrames(const haul::TeamConfig& team, const std::atomic<bool>& done) {
  m::NatNetServerOptions options;
  options.command_port = static_cast<uint16_t>(team.mocap.command_port);
  options.data_port = static_cast<uint16_t>(team.mocap.data_port);
  options.server_info.app_name = "bench";
  options.server_info.natnet_version = {4, 1, 0, 0};
  options.model_def = TenNames();
  m::NatNetServer server(options);
  std::vector<uint8_t> packet;
  auto next = std::chrono::steady_clock::now();
  for (int32_t k = 0; !done; ++k) {
    server.Poll(0);
    m::EncodeFrameOfData(TenBodies(k), options.server_info.natnet_version, &packet);
    server.Send(packet);
    next += std::chrono::microseconds(4167);  // 240 Hz
    std::this_thread::sleep_until(next);
  }
}

void BenchLatency(const haul::TeamConfig& team, double seconds) {
  const pid_t child = fork();
  if (child == 0) RunSubscriber(team);
  haul::dds::Participant participant(
      haul::ParticipantOptionsFor(team, haul::dds::kBridgeRole, "bench-bridge"));
  haul::msg::Publisher<haul::msg::MocapFrame> publisher(participant);

  std::atomic<bool> done{false};
  std::thread server_thread([&] { ServeFrames(team, done); });

  m::SourceOptions options;
  options.mocap = team.mocap;
  options.mocap.server_address = "127.0.0.1";
  auto source = m::MakeSource(m::ParseSourceSpec("natnet:unicast"), options);
  m::FrameMapper mapper(team, {m::UpAxis::kY, nullptr});
  haul::WallClock wall;
  haul::MonotonicClock mono;
  haul::msg::MocapFrame out;
  m::LatencySamples latency, before_write;
  const int64_t warmup_end = mono.NowNs() + 1000000000;  // discovery and warm caches
  const int64_t end = warmup_end + static_cast<int64_t>(seconds * 1e9);
  while (mono.NowNs() < end) {
    if (source->Next(0.1) != m::FrameSource::Status::kFrame) continue;
    mapper.Map(source->frame(), wall.NowNs(), &out);
    const int64_t mapped = mono.NowNs();
    publisher.Publish(out);
    const int64_t written = mono.NowNs();
    if (written < warmup_end) continue;
    latency.Add(written - source->received_mono_ns());
    before_write.Add(mapped - source->received_mono_ns());
  }
  done = true;
  server_thread.join();
  // The same write back to back, caches and CPU warm: what the DDS write itself costs.
  m::LatencySamples warm;
  for (int i = 0; i < 2000; ++i) {
    const int64_t t = mono.NowNs();
    publisher.Publish(out);
    warm.Add(mono.NowNs() - t);
  }
  std::printf(
      "bridge latency, packet received -> DDS write returned (240 Hz, 10 bodies, %d "
      "matched reader): %s\n",
      publisher.MatchedReaders(), latency.Summary().c_str());
  std::printf("  of which received -> MocapFrame ready (decode, map): %s\n",
              before_write.Summary().c_str());
  std::printf("  DDS write alone, back to back (warm): %s\n", warm.Summary().c_str());
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
}

struct Args {
  std::string profiles;
  double seconds = 5.0;
  int port = 27510;
};

constexpr haul::Bound kCommandPort{1.0, 65534.0, ""};  // the data port is the next one

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-mocap-bench", "[--profiles FILE] [--seconds S] [--port P]");
  flags.Text("--profiles", "FILE", &a->profiles, "DDS profiles XML (deploy/dds/haul_profiles.xml)")
      .Number("--seconds", "S", &a->seconds, haul::bounds::kDurationS,
              "latency measured this long, after 1 s of warm-up (default 5)")
      .Integer("--port", "P", &a->port, kCommandPort,
               "command port on 127.0.0.1, data port P + 1 (default 27510)")
      .Footer("Prints the figures; asserts nothing. exit: 0 done, 1 failed, 2 bad arguments\n");
  return flags;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal&) {
    const haul::TeamConfig team = Team(args.profiles, 77, static_cast<uint16_t>(args.port));
    BenchDecoder({3, 1, 0, 0});
    BenchDecoder({4, 1, 0, 0});
    BenchSessionAndMapper(team);
    BenchLatency(team, args.seconds);
    return haul::Outcome(haul::kExitOk);
  });
}
