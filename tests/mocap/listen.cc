// haul-mocap-listen: subscribes to haul/mocap_frame and prints every body of every frame as
//   frame 1010 payload id 1 valid 1 x 1.100000 y 2.000000 z 0.250000 yaw 0.100000
// in haul's world frame (yaw from the quaternion). Exits 0 after --count frames, 1 when
// --timeout-s passes first, 2 on bad arguments. With --expect-stall it then also waits until
// the stream stops: the topic's deadline is missed and the writer's liveliness is lost, which
// is how the planner notices a stalled bridge ("listen: deadline missed", "listen: writer not
// alive").
//
//   haul-mocap-listen --profiles FILE --domain ID [--count N] [--timeout-s S] [--expect-stall]

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>

#include "haul/idl/topics.h"
#include "haul/mocap_bridge/frame_mapper.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  std::string profiles;
  long domain = 0, count = 30;
  double timeout_s = 20.0;
  bool expect_stall = false;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--expect-stall") {
      expect_stall = true;
      --i;
      continue;
    }
    const std::string value = i + 1 < argc ? argv[i + 1] : "";
    if (flag == "--profiles") {
      profiles = value;
    } else if (flag == "--domain") {
      domain = std::atol(value.c_str());
    } else if (flag == "--count") {
      count = std::atol(value.c_str());
    } else if (flag == "--timeout-s") {
      timeout_s = std::atof(value.c_str());
    } else {
      std::fprintf(stderr, "haul-mocap-listen: unknown flag '%s'\n", flag.c_str());
      return 2;
    }
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  haul::dds::ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(domain);
  options.profiles_file = profiles;
  options.name = "haul-mocap-listen";
  haul::dds::Participant participant(options);
  std::mutex mutex;
  std::atomic<long> received{0};
  std::atomic<bool> deadline_missed{false}, writer_lost{false};
  haul::dds::ReaderEvents events;
  events.on_deadline_missed = [&](uint32_t) { deadline_missed = received > 0; };
  events.on_liveliness_changed = [&](int alive, int not_alive) {
    writer_lost = received > 0 && alive == 0 && not_alive > 0;
  };
  haul::msg::Subscriber<haul::msg::MocapFrame> frames(
      participant,
      [&](const haul::msg::MocapFrame& f) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const haul::msg::MocapRigidBody& b : f.bodies) {
          const double yaw = haul::mocap::YawFromQuaternion({b.qx, b.qy, b.qz, b.qw});
          std::printf("frame %llu %s id %d valid %d x %.6f y %.6f z %.6f yaw %.6f\n",
                      static_cast<unsigned long long>(f.frame_number), b.name.c_str(), b.id,
                      b.tracking_valid ? 1 : 0, b.x_m, b.y_m, b.z_m, yaw);
        }
        std::printf("frame %llu latency_capture_to_receive_ms %.3f\n",
                    static_cast<unsigned long long>(f.frame_number),
                    static_cast<double>(f.received_time_ns - f.capture_time_ns) * 1e-6);
        std::fflush(stdout);
        ++received;
      },
      {}, events);
  std::printf("listen: reader QoS: %s\n", frames.QosSummary().c_str());
  std::fflush(stdout);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!g_stop && received < count && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("listen: received %ld frames\n", received.load());
  if (received < count) return 1;
  if (!expect_stall) return 0;
  // The frames stop when the replay ends: the reader must say so by itself.
  while (!g_stop && !(deadline_missed && writer_lost) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (deadline_missed) std::printf("listen: deadline missed\n");
  if (writer_lost) std::printf("listen: writer not alive\n");
  std::fflush(stdout);
  return deadline_missed && writer_lost ? 0 : 1;
}
