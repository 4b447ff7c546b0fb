// haul-planner: the team's online receding-horizon planner (planner/include/haul/planner/online.h)
// on DDS. Reads MocapFrame and every RobotStatus, runs OnlineController at planner.control_rate_hz
// (each tick on a frame that has just arrived, see RunLoop) and publishes one RobotCommand per
// robot per tick and a PlanStatus. Robots with interface ros2 and mocap.input ros2 are reached
// on ROS 2 topics instead (team_io.h).
//
//   haul-planner --config FILE [--max-duration-s S] [--domain ID]
//
// Exit codes: 0 goal reached; 3 mission stopped by a fault (team stopped); 2 usage, config, or a
// measured formation that disagrees with the config; 1 other failure (signal, time limit, DDS).
// Every exit prints one line "haul-planner: exit N: why" on stderr, after a timing summary.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "haul/common/bounds.h"
#include "haul/common/clock.h"
#include "haul/common/flags.h"
#include "haul/common/json_writer.h"
#include "haul/common/process.h"
#include "haul/common/stats.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "haul/planner/online.h"
#include "team_io.h"

namespace {

using haul::planner::InputStore;
using haul::planner::OnlineController;

struct Args {
  std::string config;
  double max_duration_s = 0.0;  // 0: no limit
  int domain_id = -1;           // -1: the team file's
  std::string summary_json;     // empty: none
  std::string method;           // empty: planner.method of the team file
};

// --method's value: one of the team file's planner.method names.
std::string CheckMethod(const std::string& v, std::string* out) {
  std::string known;
  for (const char* m : haul::kPlannerMethodNames) {
    if (v == m) {
      *out = v;
      return "";
    }
    known += (known.empty() ? "" : ", ") + std::string(m);
  }
  return "expected one of " + known + ", got '" + v + "'";
}

constexpr haul::Bound kMaxDurationS{0.001, 1e6, "s"};

haul::Flags MakeFlags(Args* a) {
  haul::Flags flags("haul-planner", "--config FILE [--max-duration-s S] [--domain ID]");
  flags.Text("--config", "FILE", &a->config, "team file (deploy/config/team.yaml)").Require()
      .Number("--max-duration-s", "S", &a->max_duration_s, kMaxDurationS,
              "stop the team and exit 1 after S seconds (default: no limit)")
      .Integer("--domain", "ID", &a->domain_id, haul::bounds::kDomainId,
               "DDS domain 0..232 (default: dds.domain_id of the team file)")
      .Text("--summary-json", "FILE", &a->summary_json,
            "at exit, write the loop's timing summary (the summary line's figures) as JSON")
      .Custom("--method", "NAME",
              [a](const std::string& v) { return CheckMethod(v, &a->method); },
              "what plans each tick, instead of the team file's planner.method:\n"
              "fg (MR.CAP's factor graph), mpc-c-g, mpc-c-gf, mpc-p-g or mpc-p-gf")
      .Footer("exit: 0 goal reached, 3 stopped by a fault, 2 usage/config/formation error, 1 other\n");
  return flags;
}

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec * 1e-6; };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

struct LoopStats {
  std::vector<double> tick_ms;   // whole tick: copy inputs, controller, publish
  std::vector<double> solve_ms;  // around the solver only (SolveSummary), ticks that solved
  int overruns = 0;              // ticks longer than the control period
  double wall_s = 0.0;
  double cpu_s = 0.0;

  void Print(int solves) const {
    // 0 for a figure with no samples (no solve yet), as people read the line.
    auto q = [](const std::vector<double>& v, double f) { return v.empty() ? 0.0 : haul::Quantile(v, f); };
    std::fprintf(stderr,
                 "haul-planner: summary: %zu ticks in %.1f s, tick median %.3f ms p99 %.3f ms "
                 "max %.3f ms, %d solves, solve median %.3f ms p99 %.3f ms, %d overruns, CPU "
                 "%.1f %% of one core\n",
                 tick_ms.size(), wall_s, q(tick_ms, 0.5), q(tick_ms, 0.99), q(tick_ms, 1.0), solves,
                 q(solve_ms, 0.5), q(solve_ms, 0.99), overruns,
                 wall_s > 0 ? 100.0 * cpu_s / wall_s : 0.0);
  }
};

// The summary line's figures as data, for tools (bench/e2e/latency.sh): they must not parse it.
// A figure with no samples is null.
void WriteSummaryJson(const std::string& path, const LoopStats& s, int solves, int exit_code) {
  using haul::Quantile;
  haul::JsonWriter w;
  w.BeginObject().Key("ticks").Integer(static_cast<long long>(s.tick_ms.size()));
  w.Key("wall_s").Number(s.wall_s).Key("tick_ms").BeginObject();
  w.Key("median").Number(Quantile(s.tick_ms, 0.5)).Key("p99").Number(Quantile(s.tick_ms, 0.99));
  w.Key("max").Number(Quantile(s.tick_ms, 1.0)).EndObject().Key("solves").Integer(solves);
  w.Key("solve_ms").BeginObject().Key("median").Number(Quantile(s.solve_ms, 0.5));
  w.Key("p99").Number(Quantile(s.solve_ms, 0.99)).EndObject();
  w.Key("overruns").Integer(s.overruns).Key("cpu_percent_of_one_core");
  w.Number(s.wall_s > 0 ? 100.0 * s.cpu_s / s.wall_s : NAN).Key("exit").Integer(exit_code);
  w.EndObject();
  std::FILE* f = std::fopen(path.c_str(), "w");
  const bool written = f != nullptr && std::fprintf(f, "%s\n", w.str().c_str()) >= 0;
  if (f == nullptr || std::fclose(f) != 0 || !written) {
    std::fprintf(stderr, "haul-planner: --summary-json: cannot write '%s'\n", path.c_str());
  }
}

struct Io {
  haul::planner::TeamLinks& links;  // each robot's commands to its haul-agent or ROS 2 base
  haul::msg::Publisher<haul::msg::PlanStatus>& status;
  const InputStore& inputs;
  int64_t started_at_ns;  // wall clock: stamps every PlanStatus as this planner's
  const haul::StopSignal& stop;
};

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", s);
  return text;
}

// Checks the stopping tests that come from outside the controller.
void CheckOutsideStops(const Args& args, const haul::StopSignal& stop, double elapsed_s,
                       OnlineController* controller) {
  if (stop.Requested()) {
    controller->Abort(haul::planner::kExitFailure,
                      std::string("stopped by ") +
                          (stop.Received() == SIGINT ? "SIGINT" : "SIGTERM") + " before the goal");
  }
  if (args.max_duration_s > 0 && elapsed_s > args.max_duration_s) {
    controller->Abort(
        haul::planner::kExitFailure,
        "--max-duration-s " + Seconds(args.max_duration_s) + " passed before the goal");
  }
}

// Ticks follow the mocap stream: the tick due at T (every 1/rate) runs on the first frame that
// arrives within half a period of T, so each tick plans from a frame that has just come in. A
// frame already waiting when the window opens does not start it: with 120 Hz mocap and 50 Hz
// control that frame may have waited up to 8 ms, and the latency would show one peak per phase
// of frames to ticks. With no frame by T + period/2 (the stream stalled), the tick runs on the
// timer anyway, so the controller still sees the stale mocap and stops the team. Ticks are at
// least half a period apart, and on average exactly 1/rate: a late tick does not make the next
// ones burst to catch up. The frame a tick uses is the newest that has arrived, never older
// than the previous tick's.
LoopStats RunLoop(const Args& args, double rate_hz, OnlineController* controller, Io io) {
  const haul::MonotonicClock mono;
  const haul::WallClock wall;
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
  const auto half = period / 2;
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  LoopStats stats;
  auto next = start;  // when the next tick is due
  auto last_tick = start - period;
  int64_t last_tick_mono_ns = 0;
  // --max-duration-s holds however slow the loop: no wait goes past it.
  const auto limit = args.max_duration_s > 0
                         ? start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(args.max_duration_s * 1.001))
                         : std::chrono::steady_clock::time_point::max();
  while (!controller->done()) {
    io.inputs.WaitForFrame(std::min(std::max(next - half, last_tick + half), limit),
                           std::min(next + half, limit));
    const auto tick_start = std::chrono::steady_clock::now();
    last_tick = tick_start;
    last_tick_mono_ns = mono.NowNs();
    CheckOutsideStops(args, io.stop, std::chrono::duration<double>(tick_start - start).count(),
                      controller);
    const haul::planner::OnlineInputs inputs = io.inputs.Snapshot();
    // After the snapshot: its frame arrived before the tick's stamps (latency tracing).
    haul::planner::OnlineOutputs out = controller->Tick({last_tick_mono_ns, wall.NowNs()}, inputs);
    io.links.Send(out.commands);
    out.status.planner_started_at_ns = io.started_at_ns;
    if (!controller->done()) io.status.Publish(out.status);
    for (const std::string& e : out.events) std::fprintf(stderr, "haul-planner: %s\n", e.c_str());
    const double tick_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tick_start)
            .count();
    stats.tick_ms.push_back(tick_ms);
    if (out.status.solve_time_ms > 0.0) stats.solve_ms.push_back(out.status.solve_time_ms);
    if (tick_ms * 1e6 > static_cast<double>(period.count())) ++stats.overruns;
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (next + half < now) next = now;  // late: do not burst to catch up
  }
  stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.cpu_s = CpuSeconds() - cpu_start;
  return stats;
}

void PrintRejected(const InputStore::Counts& c, uint64_t misaddressed) {
  auto say = [](uint64_t n, const char* what) {
    if (n > 0)
      std::fprintf(stderr, "haul-planner: %llu %s\n", static_cast<unsigned long long>(n), what);
  };
  say(c.bad_statuses, "malformed RobotStatus samples were dropped");
  say(misaddressed, "RobotStatus samples named another robot than their topic's and were dropped");
  say(c.foreign_statuses,
      "RobotStatus samples for ROS 2 robots were ignored (their Odometry counts)");
  say(c.bad_odometry, "unusable Odometry samples were dropped");
  say(c.bad_poses, "unusable PoseStamped samples were dropped");
  if (!c.last_problem.empty()) {
    std::fprintf(stderr, "haul-planner: last dropped ROS 2 message: %s\n", c.last_problem.c_str());
  }
}

haul::Outcome Run(const Args& args, const haul::TeamConfig& config, OnlineController& controller,
                  const haul::StopSignal& stop) {
  haul::dds::ParticipantOptions po = haul::ParticipantOptionsFor(
      config, haul::dds::kPlannerRole, "haul-planner " + config.team_name);
  if (args.domain_id >= 0) po.domain_id = static_cast<uint32_t>(args.domain_id);
  haul::dds::Participant participant(po);
  const haul::MonotonicClock mono;
  InputStore store(config, mono);
  haul::planner::TeamLinks links(participant, config, &store);
  haul::msg::Publisher<haul::msg::PlanStatus> status(participant);
  std::fprintf(stderr, "haul-planner: team %s, %zu robots, method %s, domain %u, profiles %s, %s\n",
               config.team_name.c_str(), config.robots.size(), config.planner.method.c_str(),
               po.domain_id,
               participant.profiles_file().empty() ? "(none: Fast DDS defaults)"
                                                   : participant.profiles_file().c_str(),
               participant.SecuritySummary().c_str());
  for (const std::string& line : links.Describe()) {
    std::fprintf(stderr, "haul-planner: %s\n", line.c_str());
  }
  std::fprintf(stderr, "haul-planner: warm-up solves took %.1f ms\n", controller.WarmUp());
  const LoopStats stats = RunLoop(args, config.planner.control_rate_hz, &controller,
                                  {links, status, store, haul::WallClock().NowNs(), stop});
  stats.Print(controller.solves());
  if (!args.summary_json.empty()) {
    WriteSummaryJson(args.summary_json, stats, controller.solves(), controller.exit_code());
  }
  PrintRejected(store.counts(), links.MisaddressedStatuses());
  return {controller.exit_code(), controller.exit_message()};
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  haul::Flags flags = MakeFlags(&args);
  return haul::RunMain(flags, argc, argv, [&args](const haul::StopSignal& stop) -> haul::Outcome {
    haul::TeamConfig config = haul::LoadTeamConfig(args.config);
    if (!args.method.empty()) config.planner.method = args.method;
    std::unique_ptr<OnlineController> controller;
    try {
      controller = std::make_unique<OnlineController>(config);
    } catch (const std::invalid_argument& e) {  // a planner option the team file cannot make
      return {haul::kExitUsage, args.config + ": " + e.what()};
    }
    try {
      return Run(args, config, *controller, stop);
    } catch (const haul::dds::DdsError& e) {
      return {haul::kExitRuntime, std::string("DDS: ") + e.what()};
    }
  });
}
