// haul-sim: the plant simulator. Plays every robot's two ODrive motor controllers on one CAN
// bus, moves the robots and the payload, and streams NatNet mocap frames over UDP as Motive
// would, in real time. See --help and sim/scenarios/README.md.
// Exit status: 0 stopped by a signal or --duration-s, 1 runtime failure, 2 bad arguments/files.

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "haul/can/can_bus.h"
#include "haul/can/odrive_can_simple.h"
#include "haul/common/clock.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/natnet/natnet_encoder.h"
#include "haul/natnet/natnet_server.h"
#include "haul/natnet/udp_socket.h"
#include "haul/sim/plant.h"

namespace {

constexpr const char* kSynopsis =
    "--config TEAM.yaml --scenario SCENARIO.yaml --bus SPEC [options]\n"
    "\n"
    "Plays the team's motor controllers (ODrive CAN Simple, one axis per wheel) on the bus SPEC\n"
    "(socketcan:vcan0, unixbus:NAME), moves the robots and the payload, and serves NatNet mocap\n"
    "frames over UDP as Motive would (unicast to clients that CONNECT, or to a multicast group),\n"
    "in real time until SIGINT/SIGTERM or --duration-s.\n"
    "\n"
    "options:";

constexpr haul::Bound kDurationS{0.001, 1e7, "s"};

struct Args {
  std::string config, scenario, bus, truth, events_log, mocap_trace;
  haul::mocap::NatNetServerOptions natnet;
  double duration_s = 0.0;  // 0: until a signal
  uint64_t seed = 1;
};

// Named at once, with status 2, rather than when the bus or the socket is opened.
haul::Flags::Reader Bus(std::string* out) {
  return [out](const std::string& v) -> std::string {
    if (haul::CanonicalCanBus(v).empty()) {
      return "expected socketcan:IFACE or unixbus:NAME, got '" + v + "'";
    }
    *out = v;
    return "";
  };
}

// An IPv4 address; "" too when `empty_ok` (no multicast group: unicast).
haul::Flags::Reader Ipv4(std::string* out, bool empty_ok) {
  return [out, empty_ok](const std::string& v) -> std::string {
    uint32_t address = 0;
    if (!(empty_ok && v.empty()) && !haul::mocap::ParseIpv4(v, &address)) {
      return "expected an IPv4 address (a.b.c.d), got '" + v + "'";
    }
    *out = v;
    return "";
  };
}

haul::Flags MakeFlags(Args* a) {
  haul::mocap::NatNetServerOptions* n = &a->natnet;
  haul::Flags flags("haul-sim", kSynopsis);
  flags.Text("--config", "FILE", &a->config, "team config (robots, node ids, wheels, mocap bodies)")
      .Require()
      .Text("--scenario", "FILE", &a->scenario,
            "start poses, obstacles, mocap and motor models, events")
      .Require()
      .Custom("--bus", "SPEC", Bus(&a->bus), "the CAN bus every controller is played on")
      .Require()
      .Custom("--natnet-address", "ADDR", Ipv4(&n->bind_address, false),
              "IPv4 address of the NatNet command socket (127.0.0.1)")
      .Integer("--natnet-command-port", "P", &n->command_port, haul::bounds::kUdpPort,
              "NatNet command port (1510)")
      .Integer("--natnet-data-port", "P", &n->data_port, haul::bounds::kUdpPort,
              "data port announced in SERVERINFO, multicast port (1511)")
      .Custom("--natnet-multicast", "GROUP", Ipv4(&n->multicast_group, true),
              "stream to GROUP:data-port instead of unicast clients")
      .Text("--truth", "FILE.csv", &a->truth,
            "ground truth every 20 ms (poses, wheel speeds as turning)")
      .Text("--events-log", "FILE", &a->events_log,
            "events applied, axis state changes, watchdog trips, errors")
      .Text("--mocap-trace", "FILE.csv", &a->mocap_trace,
            "frame_number,send_wall_ns of every NatNet frame sent")
      .Number("--duration-s", "S", &a->duration_s, kDurationS,
              "stop after S seconds (default: run until a signal)")
      .Integer("--seed", "N", &a->seed, haul::bounds::kSeed, "seed of every random draw (1)")
      .Footer(
          "exit: 0 stopped by a signal or --duration-s, 1 runtime failure, 2 bad arguments or "
          "files\n");
  return flags;
}

// An output file, flushed and closed on destruction; none when `path` is empty.
class OutFile {
 public:
  explicit OutFile(const std::string& path) {
    if (path.empty()) return;
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot write '" + path + "'");
  }
  ~OutFile() {
    if (file_) std::fclose(file_);
  }
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;
  void Line(const std::string& text) {
    if (file_) std::fprintf(file_, "%s\n", text.c_str());
  }
  void Write(const std::string& text) {  // text that holds its own line end
    if (file_) std::fputs(text.c_str(), file_);
  }
  void Flush() {
    if (file_) std::fflush(file_);
  }

 private:
  std::FILE* file_ = nullptr;
};

struct Files {
  OutFile truth, events, trace;
  explicit Files(const Args& a) : truth(a.truth), events(a.events_log), trace(a.mocap_trace) {}
  void Flush() {
    truth.Flush();
    events.Flush();
    trace.Flush();
  }
};

std::unique_ptr<haul::can::CanBus> OpenBus(const std::string& spec, const haul::TeamConfig& team) {
  haul::can::CanBusOptions options;
  for (const haul::RobotConfig& r : team.robots) {
    options.filters.push_back(haul::can::odrive::NodeFilter(r.can.left_node_id));
    options.filters.push_back(haul::can::odrive::NodeFilter(r.can.right_node_id));
  }
  options.error_frames = false;
  options.receive_buffer_bytes = 1 << 20;
  return haul::can::OpenCanBus(spec, options);
}

void PrintPlan(const Args& a, const haul::TeamConfig& team, const haul::sim::PlantScenario& s,
               const haul::can::CanBus& bus) {
  std::printf("haul-sim: bus %s: playing %zu ODrive axes (CAN Simple)\n", bus.Name().c_str(),
              2 * team.robots.size());
  for (size_t i = 0; i < team.robots.size(); ++i) {
    const haul::RobotConfig& r = team.robots[i];
    std::printf("haul-sim: robot %u (%s): left node %u, right node %u, start offset (%g, %g)\n",
                r.id, r.mocap_body.c_str(), r.can.left_node_id, r.can.right_node_id,
                s.formation_P[i].x_m, s.formation_P[i].y_m);
  }
  const bool multicast = !a.natnet.multicast_group.empty();
  std::printf(
      "haul-sim: NatNet %s on %s:%u (command), data %s:%u, %g Hz, bodies: %s and %zu "
      "robots, up axis %s\n",
      s.mocap.natnet_version.c_str(), a.natnet.bind_address.c_str(), a.natnet.command_port,
      multicast ? a.natnet.multicast_group.c_str() : "unicast", a.natnet.data_port, s.mocap.rate_hz,
      team.payload_mocap_body.c_str(), team.robots.size(),
      s.mocap.up_axis == haul::sim::MocapUpAxis::kY ? "y" : "z");
  std::printf("haul-sim: scenario %s: start (%g, %g, %g), %zu obstacles, %zu events\n",
              s.source.c_str(), s.start_W.x_m, s.start_W.y_m, s.start_W.yaw_rad, s.obstacles.size(),
              s.events.size());
  std::fflush(stdout);
}

// The real-time loop: bus in, plant, bus and NatNet out, files.
class Runner {
 public:
  Runner(const Args& args, const haul::TeamConfig& team, const haul::sim::PlantScenario& s,
         const haul::StopSignal& stop)
      : args_(args),
        stop_(stop),
        plant_(team, s, {args.seed, 0.002}),
        tick_ns_(static_cast<int64_t>(s.tick_s * 1e9 + 0.5)),
        bus_(OpenBus(args.bus, team)),
        files_(args) {
    haul::mocap::NatNetServerOptions o = args.natnet;
    o.server_info.app_name = "haul-sim";
    o.server_info.app_version = {3, 1, 0, 0};
    o.server_info.natnet_version = plant_.natnet_version();
    o.model_def = plant_.model_def();
    server_ = std::make_unique<haul::mocap::NatNetServer>(o);
    files_.truth.Line(haul::sim::TruthCsvHeader(team));
    files_.trace.Line("frame_number,send_wall_ns");
    PrintPlan(args, team, s, *bus_);
  }

  haul::Outcome Run() {
    const int64_t start_ns = mono_.NowNs();
    // Time 0 on the wall clock, so other processes' logs can be put on the simulator's time.
    files_.events.Write(
        haul::sim::EventJsonLine({0.0, "start", {{"wall_ns", std::to_string(wall_.NowNs())}}}));
    files_.events.Flush();  // at once: haul-launch schedules faults on this time
    int64_t next_truth_ns = 0, next_flush_ns = 1000000000;
    const auto end_ns = static_cast<int64_t>(args_.duration_s * 1e9);
    while (!stop_.Requested()) {
      const int64_t t_ns = mono_.NowNs() - start_ns;
      if (end_ns > 0 && t_ns >= end_ns) break;
      NoteStall(t_ns);
      // Frames first: after a late tick, what was heard meanwhile must feed the watchdogs before
      // they are checked.
      ReceiveFrames(t_ns);
      Step(t_ns);
      if (t_ns >= next_truth_ns) {
        files_.truth.Line(haul::sim::TruthCsvRow(plant_.Truth()));
        next_truth_ns += 20000000;
      }
      if (t_ns >= next_flush_ns) {
        files_.Flush();
        next_flush_ns += 1000000000;
      }
      WaitForNextTick(start_ns, start_ns + (t_ns / tick_ns_ + 1) * tick_ns_);
    }
    files_.Flush();
    Report();
    if (!stop_.Requested()) return {haul::kExitOk, "--duration-s reached"};
    return {haul::kExitOk, stop_.Received() == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM"};
  }

 private:
  // Ticks on an absolute schedule (tick_s, 1 ms by default), so the rate does not depend on how
  // a transport's Receive rounds its timeout. Between ticks the loop waits on the bus, so a frame
  // is handled when it arrives, stamped with its arrival time, as a controller's CAN interrupt
  // would; the last part of a millisecond is slept.
  void WaitForNextTick(int64_t start_ns, int64_t tick_at_ns) {
    for (;;) {
      const int64_t left_ns = tick_at_ns - mono_.NowNs();
      if (left_ns <= 0 || stop_.Requested()) return;
      const int left_ms = static_cast<int>(left_ns / 1000000);
      haul::can::CanFrame f;
      if (left_ms == 0) break;
      const haul::can::ReceiveResult r = bus_->Receive(&f, left_ms);
      if (r == haul::can::ReceiveResult::kFrame) {
        plant_.HandleFrame(f, mono_.NowNs() - start_ns);
      } else if (r == haul::can::ReceiveResult::kError) {
        break;  // counted by the bus; the next tick's receive reports it again
      }
    }
    SleepUntil(tick_at_ns);
  }
  void SleepUntil(int64_t mono_ns) const {
    const timespec at{static_cast<time_t>(mono_ns / 1000000000),
                      static_cast<long>(mono_ns % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR &&
           !stop_.Requested()) {
    }
  }

  // The simulator stands in for hardware that is never starved (motor controllers, cameras):
  // a loop that ran late by more than kStallNs is said in the events log (kind "stalled"),
  // so a drill that failed because the simulator itself was not scheduled says so.
  void NoteStall(int64_t t_ns) {
    constexpr int64_t kStallNs = 50000000;
    const int64_t gap_ns = t_ns - last_tick_t_ns_;
    if (last_tick_t_ns_ >= 0 && gap_ns > kStallNs) {
      char gap[32];
      std::snprintf(gap, sizeof(gap), "%.3f", gap_ns * 1e-9);
      files_.events.Write(haul::sim::EventJsonLine({t_ns * 1e-9, "stalled", {{"gap_s", gap}}}));
      ++stalls_;
      max_stall_ns_ = std::max(max_stall_ns_, gap_ns);
    }
    last_tick_t_ns_ = t_ns;
  }

  void ReceiveFrames(int64_t t_ns) {
    haul::can::CanFrame f;
    while (bus_->Receive(&f, 0) == haul::can::ReceiveResult::kFrame) plant_.HandleFrame(f, t_ns);
  }

  void Step(int64_t t_ns) {
    server_->Poll(0);
    out_.Clear();
    plant_.Advance(t_ns, &out_);
    for (const haul::can::CanFrame& f : out_.can_frames) {
      if (bus_->Send(f) != haul::can::SendResult::kOk) ++send_failures_;
    }
    for (const haul::mocap::FrameOfData& frame : out_.mocap_frames) {
      haul::mocap::EncodeFrameOfData(frame, plant_.natnet_version(), &packet_);
      const int64_t sent_ns = wall_.NowNs();  // before the send: the bridge may hear it first
      server_->Send(packet_);
      files_.trace.Line(std::to_string(frame.frame_number) + "," + std::to_string(sent_ns));
    }
    for (const haul::sim::SimEvent& e : plant_.TakeLog()) {
      files_.events.Write(haul::sim::EventJsonLine(e));
    }
  }

  void Report() {
    const haul::sim::PlantCounters c = plant_.counters();
    std::fprintf(stderr,
                 "haul-sim: heard %" PRIu64 " frames (%" PRIu64 " dropped), dropped %" PRIu64
                 " of ours, flood %" PRIu64 ", send failures %" PRIu64
                 "; mocap frames sent %" PRIu64 ", lost %" PRIu64 "; NatNet clients %zu\n",
                 c.frames_heard, c.frames_dropped_in, c.frames_dropped_out, c.flood_frames,
                 send_failures_, c.mocap_frames, c.mocap_frames_dropped, server_->clients());
    std::fputs(plant_.ObstacleReport().c_str(), stderr);
    std::fprintf(stderr, "haul-sim: %" PRIu64 " stalls of the loop over 50 ms (longest %.3f s)\n",
                 stalls_, max_stall_ns_ * 1e-9);
  }

  const Args& args_;
  const haul::StopSignal& stop_;
  haul::MonotonicClock mono_;
  haul::WallClock wall_;
  haul::sim::Plant plant_;
  const int64_t tick_ns_;
  std::unique_ptr<haul::can::CanBus> bus_;
  std::unique_ptr<haul::mocap::NatNetServer> server_;
  Files files_;
  haul::sim::PlantOutput out_;
  std::vector<uint8_t> packet_;
  uint64_t send_failures_ = 0;
  int64_t last_tick_t_ns_ = -1;
  uint64_t stalls_ = 0;
  int64_t max_stall_ns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) {
    const haul::TeamConfig team = haul::LoadTeamConfig(args.config);
    const haul::sim::PlantScenario scenario = haul::sim::LoadPlantScenario(args.scenario, team);
    Runner runner(args, team, scenario, stop);
    return runner.Run();
  });
}
