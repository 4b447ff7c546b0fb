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
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "haul/common/process.h"
#include "haul/idl/topics.h"
#include "haul/mocap_bridge/frame_mapper.h"

namespace {

using Clock = std::chrono::steady_clock;

constexpr haul::Bound kFrames{0.0, 1e9, "frames"};

struct Args {
  std::string profiles;
  int domain = 0;
  int count = 30;
  double timeout_s = 20.0;
  bool expect_stall = false;
};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-mocap-listen",
                    "--profiles FILE --domain ID [--count N] [--timeout-s S] [--expect-stall]");
  flags.Text("--profiles", "FILE", &a->profiles, "DDS profiles XML")
      .Integer("--domain", "ID", &a->domain, haul::bounds::kDomainId, "DDS domain (default 0)")
      .Integer("--count", "N", &a->count, kFrames, "frames to receive (default 30)")
      .Number("--timeout-s", "S", &a->timeout_s, haul::bounds::kTimeoutS,
              "give up after S seconds (default 20)")
      .Switch("--expect-stall", &a->expect_stall,
              "then wait until the stream stops: deadline missed and writer not alive")
      .Footer(
          "exit: 0 --count frames (and the stall, with --expect-stall), 1 --timeout-s passed "
          "first,\n2 bad arguments\n");
  return flags;
}

// What the reader has seen; written from DDS's threads.
struct Seen {
  std::mutex print_mutex;
  std::atomic<long> received{0};
  std::atomic<bool> deadline_missed{false};
  std::atomic<bool> writer_lost{false};
};

void PrintFrame(const haul::msg::MocapFrame& f) {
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
}

haul::dds::ReaderEvents EventsInto(Seen* seen) {
  haul::dds::ReaderEvents events;
  events.on_deadline_missed = [seen](uint32_t) { seen->deadline_missed = seen->received > 0; };
  events.on_liveliness_changed = [seen](int alive, int not_alive) {
    seen->writer_lost = seen->received > 0 && alive == 0 && not_alive > 0;
  };
  return events;
}

// Polls `done` every `step` until it holds, a stop signal comes or `deadline` passes.
void WaitUntil(const std::function<bool()>& done, const haul::StopSignal& stop,
               Clock::time_point deadline, std::chrono::milliseconds step) {
  while (!stop.Requested() && !done() && Clock::now() < deadline) {
    std::this_thread::sleep_for(step);
  }
}

haul::Outcome Listen(const Args& args, const haul::StopSignal& stop) {
  haul::dds::ParticipantOptions options;
  options.domain_id = static_cast<uint32_t>(args.domain);
  options.profiles_file = args.profiles;
  options.name = "haul-mocap-listen";
  haul::dds::Participant participant(options);
  Seen seen;
  haul::msg::Subscriber<haul::msg::MocapFrame> frames(
      participant,
      [&seen](const haul::msg::MocapFrame& f) {
        std::lock_guard<std::mutex> lock(seen.print_mutex);
        PrintFrame(f);
        ++seen.received;
      },
      {}, EventsInto(&seen));
  std::printf("listen: reader QoS: %s\n", frames.QosSummary().c_str());
  std::fflush(stdout);
  const Clock::time_point deadline =
      Clock::now() +
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(args.timeout_s));
  WaitUntil([&] { return seen.received >= args.count; }, stop, deadline,
            std::chrono::milliseconds(20));
  std::printf("listen: received %ld frames\n", seen.received.load());
  if (seen.received < args.count) return haul::kExitRuntime;
  if (!args.expect_stall) return haul::kExitOk;
  // The frames stop when the replay ends: the reader must say so by itself.
  WaitUntil([&] { return seen.deadline_missed && seen.writer_lost; }, stop, deadline,
            std::chrono::milliseconds(10));
  if (seen.deadline_missed) std::printf("listen: deadline missed\n");
  if (seen.writer_lost) std::printf("listen: writer not alive\n");
  std::fflush(stdout);
  return seen.deadline_missed && seen.writer_lost ? haul::kExitOk : haul::kExitRuntime;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv,
                       [&args](const haul::StopSignal& stop) { return Listen(args, stop); });
}
