#include "runner.h"

#include <systemd/sd-daemon.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "haul/common/clock.h"
#include "haul/common/json_writer.h"
#include "haul/common/stats.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "haul/robot_agent/agent.h"
#include "realtime.h"

namespace haul::agent {
namespace {

constexpr int kReceiveBufferBytes = 64 * 1024;
// --trace's columns: wall-clock ns but the first (robot.idl LatencyStamps, then the agent's).
constexpr const char* kTraceHeader =
    "frame_number,can_write_wall_ns,frame_received_ns,frame_written_ns,planner_received_ns,"
    "tick_start_ns,command_written_ns,agent_received_ns";

struct Loaded {
  TeamConfig team;
  RobotConfig robot;
  std::string bus;
  std::string trace_file;
  std::string counters_file;
};

// Exit status 2 with a message naming the file or the flag, or the loaded robot.
bool Load(const CliOptions& o, Loaded* loaded, std::ostream& err) {
  try {
    loaded->team = LoadTeamConfig(o.config_file);
  } catch (const ConfigError& e) {
    err << "haul-agent: " << e.what() << "\n";
    return false;
  }
  const RobotConfig* robot = loaded->team.FindRobot(o.robot_id);
  if (robot == nullptr) {
    std::string ids;
    for (const RobotConfig& r : loaded->team.robots)
      ids += (ids.empty() ? "" : ", ") + std::to_string(r.id);
    err << "haul-agent: --robot " << o.robot_id << ": no such robot in " << o.config_file
        << " (ids: " << ids << ")\n";
    return false;
  }
  if (robot->interface == RobotInterface::kRos2) {
    err << "haul-agent: --robot " << o.robot_id << ": robot " << o.robot_id
        << " has interface ros2 in " << o.config_file
        << " (its own ROS 2 base driver drives it, not haul-agent)\n";
    return false;
  }
  loaded->robot = *robot;
  loaded->trace_file = o.trace_file;
  loaded->counters_file = o.counters_file;
  loaded->bus = o.can_bus.empty() ? robot->can.interface : o.can_bus;
  try {
    can::ParseCanBusSpec(loaded->bus);
  } catch (const can::CanError& e) {
    err << "haul-agent: " << (o.can_bus.empty() ? "can.interface" : "--can") << ": " << e.what()
        << "\n";
    return false;
  }
  return true;
}

std::string DescribeTransport(const std::string& spec) {
  const can::CanBusSpec s = can::ParseCanBusSpec(spec);
  if (s.transport == "socketcan") return "SocketCAN raw socket on " + s.name;
  return "userspace virtual bus '" + s.name + "' (a shared-memory ring, no kernel CAN)";
}

// The control loop and its helpers; one per process.
class Process {
 public:
  Process(const Loaded& loaded, const haul::StopSignal& stop) : loaded_(loaded), stop_(stop) {}

  int Run() {
    const RobotConfig& r = loaded_.robot;
    Say("robot " + std::to_string(r.id) + ": CAN transport " + loaded_.bus + " (" +
        DescribeTransport(loaded_.bus) + "), protocol " + ToString(r.can.protocol) + ", nodes " +
        std::to_string(r.can.left_node_id) + " (left) / " + std::to_string(r.can.right_node_id) +
        " (right), " + std::to_string(static_cast<int>(r.agent.control_rate_hz)) + " Hz");
    can::CanBusOptions bus_options;
    bus_options.filters = Agent::ReceiveFilters(r);
    bus_options.receive_buffer_bytes = kReceiveBufferBytes;
    bus_ = can::OpenCanBus(loaded_.bus, bus_options);
    agent_ = std::make_unique<Agent>(r, *bus_, wall_);

    dds::Participant participant(ParticipantOptionsFor(loaded_.team, dds::AgentRole(r.id),
                                                       "haul-agent-" + std::to_string(r.id)));
    msg::Publisher<msg::RobotStatus> status(participant, {msg::RobotStatusTopic(r.id)});
    dds::ReaderEvents events;
    events.on_liveliness_changed = [this](int alive, int) {
      agent_->OnPlannerLiveliness(alive, mono_.NowNs());
    };
    events.on_deadline_missed = [this](uint32_t) { agent_->OnDeadlineMissed(); };
    msg::Subscriber<msg::RobotCommand> commands(
        participant, [this](const msg::RobotCommand& c) { OnCommand(c); },
        {msg::RobotCommandTopic(r.id)}, events);
    Say("command reader QoS: " + commands.QosSummary() + "; " + participant.SecuritySummary());

    // After the participant: its threads keep the normal policy (they do not inherit ours).
    if (r.agent.lock_memory) Warn("agent.lock_memory", LockMemory(), "memory locked");
    std::thread reader([this] {
      RealTimeThread("CAN reader");
      ReadBus();
    });
    RealTimeThread("control loop");
    const int status_code = Loop(status);
    reading_ = false;
    reader.join();
    PrintSummary();
    WriteCounters();
    return status_code;
  }

 private:
  // The periodic side of the loop: steps when no command has for a period, publishes the
  // status, pings systemd's watchdog and watches the start-up.
  int Loop(msg::Publisher<msg::RobotStatus>& status) {
    uint64_t watchdog_us = 0;
    const bool watchdog = sd_watchdog_enabled(0, &watchdog_us) > 0;
    int64_t last_ping_ns = 0;
    bool notified_ready = false;
    {
      std::lock_guard<std::mutex> lock(step_mutex_);
      next_step_ns_ = mono_.NowNs();
      agent_->Start(next_step_ns_);
    }
    int exit_code = 0;
    while (!stop_.Requested()) {
      if (WaitForStepOrCommand()) StepAndRecord(mono_.NowNs());
      const int64_t now = mono_.NowNs();
      status.Publish(agent_->Status(now));
      PrintLog();
      if (watchdog && now - last_ping_ns >= static_cast<int64_t>(watchdog_us) * 250) {
        sd_notify(0, "WATCHDOG=1");  // from the loop itself: a stuck loop gets restarted
        last_ping_ns = now;
      }
      if (!notified_ready && agent_->ready()) {
        sd_notify(0, "READY=1\nSTATUS=both axes in closed-loop control");
        notified_ready = true;
      }
      if (!agent_->start_error().empty()) {
        Say("start failed: " + agent_->start_error());
        exit_code = 1;
        break;
      }
    }
    sd_notify(0, "STOPPING=1");
    const int64_t now = mono_.NowNs();
    {
      std::lock_guard<std::mutex> lock(step_mutex_);
      stopping_ = true;
      agent_->Stop(now);
    }
    status.Publish(agent_->Status(now));
    PrintLog();
    WriteTrace();
    return exit_code;
  }

  // A command for this robot is acted on at once, on the DDS thread (Step does not block or
  // throw), so its frames leave without waiting for the loop's thread to be scheduled; the
  // periodic step is then due one period later. A token bucket (a burst of kBurst, refilled at
  // twice the control rate) keeps a planner that sends too fast from flooding the bus: without
  // a token the command is acted on when the next one is due, by the loop.
  void OnCommand(const msg::RobotCommand& c) {
    const int64_t now = mono_.NowNs();
    agent_->OnCommand(c, now);
    if (c.robot_id != loaded_.robot.id) return;
    {
      std::lock_guard<std::mutex> lock(wake_mutex_);
      const int64_t refill_ns = period_ns_ / 2;
      tokens_ = std::min(kBurst, tokens_ + static_cast<double>(now - tokens_at_ns_) /
                                               static_cast<double>(refill_ns));
      tokens_at_ns_ = now;
      if (tokens_ < 1.0) {
        const int64_t token_at = now + static_cast<int64_t>((1.0 - tokens_) * refill_ns);
        if (token_at < next_step_ns_.load()) next_step_ns_ = token_at;
        wake_cv_.notify_one();
        return;
      }
      tokens_ -= 1.0;
    }
    StepAndRecord(now);
    {
      std::lock_guard<std::mutex> lock(wake_mutex_);
      commanded_ = true;
    }
    wake_cv_.notify_one();
  }

  // Returns true when the periodic step is due, false when woken because a command stepped.
  bool WaitForStepOrCommand() {
    std::unique_lock<std::mutex> lock(wake_mutex_);
    for (;;) {
      const int64_t due = next_step_ns_.load();
      if (stop_.Requested() || std::exchange(commanded_, false)) return false;
      if (mono_.NowNs() >= due) return true;
      wake_cv_.wait_until(lock,
                          std::chrono::steady_clock::time_point(std::chrono::nanoseconds(due)));
    }
  }

  void StepAndRecord(int64_t now) {
    std::lock_guard<std::mutex> lock(step_mutex_);
    if (stopping_) return;
    const StepReport report = agent_->Step(now);
    next_step_ns_ = now + period_ns_;
    if (report.command_rx_ns >= 0 && latencies_ns_.size() < 1000000) {
      latencies_ns_.push_back(mono_.NowNs() - report.command_rx_ns);
      if (!loaded_.trace_file.empty() && report.frames > 0) {
        const int64_t wall_now = wall_.NowNs();
        const int64_t rx_wall = wall_now - (mono_.NowNs() - report.command_rx_ns);
        trace_.push_back({report.command_source_frame, wall_now, rx_wall, report.command_latency});
      }
    }
  }

  // Frames count from when they reached the bus, and the agent learns when the queue was
  // drained: a reader that was not scheduled for a while is late, not deaf.
  void ReadBus() {
    can::CanFrame frame;
    can::ReceiveInfo info;
    while (reading_) {
      const can::ReceiveResult r = bus_->Receive(&frame, 20, &info);
      if (r == can::ReceiveResult::kFrame) {
        agent_->OnFrame(frame, info.arrival_ns >= 0 ? info.arrival_ns : mono_.NowNs());
      }
      if (r != can::ReceiveResult::kError && info.drained) agent_->OnBusDrained(info.drained_ns);
      if (r == can::ReceiveResult::kError) {
        Say("CAN receive: " + bus_->last_error());
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
  }

  // The calling thread at agent.realtime_priority, if the team file asks for it.
  void RealTimeThread(const std::string& which) {
    const int priority = loaded_.robot.agent.realtime_priority;
    if (priority == 0) return;
    const std::string why_not = UseFifoScheduling(priority);
    Warn("agent.realtime_priority", why_not.empty() ? "" : which + " thread: " + why_not,
         which + " thread at SCHED_FIFO priority " + std::to_string(priority));
  }
  // "key: done" when `why_not` is empty, else a warning: the agent goes on without it.
  void Warn(const std::string& key, const std::string& why_not, const std::string& done) const {
    Say(why_not.empty() ? key + ": " + done : "warning: " + key + ": " + why_not);
  }

  void PrintLog() {
    for (const std::string& line : agent_->TakeLog()) Say(line);
  }

  void PrintSummary() {
    const AgentCounters c = agent_->counters();
    Say("commands: " + std::to_string(c.accepted) + " accepted, " +
        std::to_string(c.rejected_malformed) + " malformed, " +
        std::to_string(c.rejected_out_of_range) + " out of range, " +
        std::to_string(c.rejected_expired) + " expired, " + std::to_string(c.rejected_sequence) +
        " out of sequence, " + std::to_string(c.other_robot) + " for other robots; frames: " +
        std::to_string(c.frames_sent) + " sent, " + std::to_string(c.send_back_pressure) +
        " dropped (queue full), " + std::to_string(c.send_errors) + " send errors, " +
        std::to_string(c.bus_error_frames) + " error frames");
    Say("safety: " + std::to_string(c.unsafe_setpoints) + " unsafe wheel setpoints refused, " +
        std::to_string(c.nonfinite_inputs) + " non-finite CAN inputs dropped");
    std::vector<double> latencies_us;
    for (int64_t ns : latencies_ns_) latencies_us.push_back(static_cast<double>(ns) * 1e-3);
    if (!latencies_ns_.empty()) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "command-to-CAN latency: median %.1f us, p99 %.1f us, max %.1f us over %zu",
                    haul::Quantile(latencies_us, 0.5), haul::Quantile(latencies_us, 0.99),
                    haul::Quantile(latencies_us, 1.0),
                    latencies_ns_.size());
      Say(text);
    }
  }

  // --counters: telemetry as data, for drills (haul-drill reads it), written once at exit.
  void WriteCounters() const {
    if (loaded_.counters_file.empty()) return;
    const AgentCounters c = agent_->counters();
    const can::CanBusCounters b = bus_->counters();
    JsonWriter w;
    w.BeginObject().Key("robot").Integer(loaded_.robot.id).Key("bus").String(bus_->Name());
    const std::pair<const char*, uint64_t> fields[] = {
        {"accepted", c.accepted}, {"rejected_malformed", c.rejected_malformed},
        {"rejected_out_of_range", c.rejected_out_of_range},
        {"rejected_expired", c.rejected_expired}, {"frames_sent", c.frames_sent},
        {"send_back_pressure", c.send_back_pressure}, {"send_errors", c.send_errors},
        {"bus_error_frames", c.bus_error_frames}, {"frames_heard", c.frames_heard},
        {"foreign_frames", c.foreign_frames}, {"unsafe_setpoints", c.unsafe_setpoints},
        {"bus_sent", b.sent}, {"bus_back_pressure", b.back_pressure},
        {"bus_received", b.received}, {"bus_receive_overruns", b.receive_overruns}};
    for (const auto& [key, value] : fields) w.Key(key).Integer(static_cast<long long>(value));
    w.EndObject();
    std::ofstream out(loaded_.counters_file);
    out << w.str() << "\n";
    if (!out) Say("--counters: cannot write " + loaded_.counters_file);
  }

  // The latency trace, written once at exit so the control path does no file I/O.
  void WriteTrace() {
    if (loaded_.trace_file.empty()) return;
    std::FILE* f = std::fopen(loaded_.trace_file.c_str(), "w");
    if (f == nullptr) {
      Say("--trace: cannot write " + loaded_.trace_file);
      return;
    }
    std::fprintf(f, "%s\n", kTraceHeader);
    std::lock_guard<std::mutex> lock(step_mutex_);
    for (const TraceRow& row : trace_) {
      const msg::LatencyStamps& l = row.stamps;
      std::fprintf(f, "%llu,%lld,%lld,%lld,%lld,%lld,%lld,%lld\n",
                   static_cast<unsigned long long>(row.frame), static_cast<long long>(row.can_ns),
                   static_cast<long long>(l.frame_received_ns),
                   static_cast<long long>(l.frame_written_ns),
                   static_cast<long long>(l.planner_received_ns),
                   static_cast<long long>(l.tick_start_ns),
                   static_cast<long long>(l.command_written_ns),
                   static_cast<long long>(row.received_ns));
    }
    std::fclose(f);
  }

  void Say(const std::string& line) const {
    std::printf("haul-agent[%u]: %s\n", loaded_.robot.id, line.c_str());
    std::fflush(stdout);
  }

  const Loaded& loaded_;
  const haul::StopSignal& stop_;
  MonotonicClock mono_;
  WallClock wall_;
  // One row per command first acted on: wall ns of its CAN frame, of its arrival here, and
  // the stamps it carried.
  struct TraceRow {
    uint64_t frame = 0;
    int64_t can_ns = 0;
    int64_t received_ns = 0;
    msg::LatencyStamps stamps;
  };
  std::vector<TraceRow> trace_;  // guarded by step_mutex_
  std::unique_ptr<can::CanBus> bus_;
  std::unique_ptr<Agent> agent_;
  std::atomic<bool> reading_{true};
  const int64_t period_ns_ = static_cast<int64_t>(1e9 / loaded_.robot.agent.control_rate_hz);
  std::mutex step_mutex_;  // one Step at a time; guards latencies_ns_ and stopping_
  bool stopping_ = false;
  std::atomic<int64_t> next_step_ns_{0};
  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
  bool commanded_ = false;
  static constexpr double kBurst = 3.0;
  double tokens_ = kBurst;  // guarded by wake_mutex_, as is tokens_at_ns_
  int64_t tokens_at_ns_ = 0;
  std::vector<int64_t> latencies_ns_;
};

}  // namespace

int RunAgentProcess(const CliOptions& options, const haul::StopSignal& stop) {
  Loaded loaded;
  if (!Load(options, &loaded, std::cerr)) return 2;
  try {
    Process process(loaded, stop);
    return process.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haul-agent: %s\n", e.what());
    return 1;
  }
}

int RunDryRun(const CliOptions& options, std::ostream& out, std::ostream& err) {
  Loaded loaded;
  if (!Load(options, &loaded, err)) return 2;
  can::MemoryCanHub nowhere;  // the agent needs a bus; this one reaches no process
  const std::unique_ptr<can::CanBus> bus = nowhere.Connect();
  WallClock wall;
  const Agent agent(loaded.robot, *bus, wall);
  std::string error;
  const std::vector<can::CanFrame> frames = agent.SteadyStateFrames(options.twist, &error);
  if (!error.empty()) {
    err << "haul-agent: --twist: " << error << "\n";
    return 2;
  }
  const can::CanBusSpec spec = can::ParseCanBusSpec(loaded.bus);
  const std::string interface = spec.transport == "socketcan" ? spec.name : loaded.bus;
  for (const can::CanFrame& f : frames) out << can::CandumpLogLine(0.0, interface, f) << "\n";
  return 0;
}

int RunStopMotors(const CliOptions& options, std::ostream& out, std::ostream& err) {
  Loaded loaded;
  if (!Load(options, &loaded, err)) return 2;
  const RobotConfig& r = loaded.robot;
  try {
    const std::vector<can::CanFrame> frames = Agent::StopFrames(r);
    can::CanBusOptions bus_options;
    bus_options.filters = {{0x7FF, 0x7FF}};  // sends only: receive (almost) nothing
    bus_options.error_frames = false;
    const std::unique_ptr<can::CanBus> bus = can::OpenCanBus(loaded.bus, bus_options);
    // Three rounds: a controller that missed one (busy bus, still booting) gets the next.
    int refused = 0;
    for (int round = 0; round < 3; ++round) {
      if (round > 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      for (const can::CanFrame& f : frames) refused += bus->Send(f) != can::SendResult::kOk;
    }
    out << "haul-agent[" << r.id << "]: --stop-motors: zero speed and idle sent to nodes "
        << r.can.left_node_id << " and " << r.can.right_node_id << " on " << loaded.bus << " ("
        << refused << " of " << 3 * frames.size() << " frames refused"
        << (refused > 0 ? ": " + bus->last_error() : std::string()) << ")\n";
    return refused == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    err << "haul-agent: --stop-motors: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace haul::agent
