// haul-launch's orchestration: one run of the team (RunTeam) and the command line (Launch).
// The pieces: launch_options (flags, binaries, bus), launch_processes (the children),
// launch_schedule (the faults), launch_truth (ground truth and traces), launch_report.
#include "haul/bench/launch.h"

#include <chrono>
#include <csignal>
#include <mutex>
#include <ostream>
#include <thread>

#include "flags.h"
#include "haul/common/process.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "launch_options.h"
#include "launch_processes.h"
#include "launch_report.h"
#include "launch_schedule.h"
#include "launch_truth.h"

namespace haul::bench {
namespace {

using internal::Binaries;
using internal::Child;
using internal::ChooseBus;
using internal::FindBinary;
using internal::LaunchFlags;
using internal::MakeDirs;
using internal::MetricsJson;
using internal::Options;
using internal::PathsSvg;
using internal::ProcessGroup;
using internal::RunOutcome;
using internal::Schedule;
using internal::Stem;
using internal::SummaryTable;
using internal::Timeline;
using SteadyClock = std::chrono::steady_clock;


// What haul-planner's PlanStatus said, from the DDS callback's thread.
struct PlanLog {
  std::mutex mutex;
  std::vector<double> solve_ms;
  std::vector<double> tick_ms;
  std::string last_detail;
  uint32_t total_steps = 0;
};

void RecordPlanStatus(const msg::PlanStatus& s, PlanLog* plan) {
  std::lock_guard<std::mutex> lock(plan->mutex);
  if (s.iterations > 0) plan->solve_ms.push_back(s.solve_time_ms);
  plan->tick_ms.push_back(s.tick_time_ms);
  plan->last_detail = "step " + std::to_string(s.step) + "/" + std::to_string(s.total_steps) +
                      ", " + std::to_string(s.distance_to_goal_m).substr(0, 5) + " m to go" +
                      (s.detail.empty() ? "" : " (" + s.detail.substr(0, s.detail.find(':')) + ")");
}

// What drives a robot's motors in the run: its haul-agent, or, for interface ros2, the ROS 2
// base driver haul-ros2-base plays in its place.
bool IsRos2(const RobotConfig& r) { return r.interface == RobotInterface::kRos2; }
std::string RobotProcessName(const RobotConfig& r) {
  return (IsRos2(r) ? "haul-ros2-base-" : "haul-agent-") + std::to_string(r.id);
}
std::vector<std::string> RobotProcessArgs(const Options& o, const RobotConfig& r,
                                          const Binaries& bin, const std::string& bus,
                                          const std::string& logs) {
  const std::string id = std::to_string(r.id);
  if (IsRos2(r)) return {bin.ros2_base, "--config", o.team_file, "--robot", id, "--can", bus};
  return {bin.agent,  "--config", o.team_file, "--robot",
          id,         "--can",    bus,         "--trace",
          logs + "/agent_" + id + "_trace.csv", "--counters",
          logs + "/agent_" + id + "_counters.json"};
}

// The processes that drive the robots' motors, in team order.
std::vector<std::string> AgentNames(const TeamConfig& team) {
  std::vector<std::string> names;
  for (const RobotConfig& r : team.robots) names.push_back(RobotProcessName(r));
  return names;
}

// The team file, checked for what a simulated run needs. Throws UsageError.
TeamConfig LoadRunTeam(const std::string& team_file) {
  TeamConfig team;
  try {
    team = LoadTeamConfig(team_file);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  if (team.mocap.input != PoseSource::kBridge) {
    throw UsageError(team_file +
                     ": mocap.input: haul-sim streams NatNet for haul-mocap-bridge; a run "
                     "needs mocap.input bridge, got " +
                     ToString(team.mocap.input));
  }
  return team;
}

Binaries FindBinaries(const Options& o, const TeamConfig& team) {
  Binaries bin{FindBinary(o, "haul-sim", "sim"), FindBinary(o, "haul-agent", "robot_agent"),
               FindBinary(o, "haul-mocap-bridge", "mocap_bridge"),
               FindBinary(o, "haul-planner", "planner"), ""};
  for (const RobotConfig& rc : team.robots) {
    if (IsRos2(rc)) bin.ros2_base = FindBinary(o, "haul-ros2-base", "sim");
  }
  return bin;
}

// Starts haul-sim, the agents and the bridge; returns haul-planner's command line, which the
// caller starts (at once, or at planner_start_s).
std::vector<std::string> StartTeam(const Options& o, const TeamConfig& team, const Binaries& bin,
                                   const std::string& bus, const std::string& logs,
                                   ProcessGroup* procs, Timeline* timeline) {
  std::vector<std::string> sim = {bin.sim, "--config", o.team_file, "--scenario", o.scenario_file,
                                  "--bus", bus, "--truth", logs + "/truth.csv", "--events-log",
                                  logs + "/events.log", "--mocap-trace", logs + "/mocap_trace.csv"};
  if (o.sim_seed > 0) sim.insert(sim.end(), {"--seed", std::to_string(o.sim_seed)});
  procs->Start("haul-sim", sim, logs + "/haul-sim.log");
  timeline->Add("start haul-sim");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // axes and NatNet server up
  for (const RobotConfig& r : team.robots) {
    procs->Start(RobotProcessName(r), RobotProcessArgs(o, r, bin, bus, logs),
                 logs + "/" + RobotProcessName(r) + ".log");
    timeline->Add("start " + RobotProcessName(r));
  }
  procs->Start("haul-mocap-bridge",
               {bin.bridge, "--config", o.team_file, "--source", "natnet:unicast:127.0.0.1"},
               logs + "/haul-mocap-bridge.log");
  timeline->Add("start haul-mocap-bridge");
  std::vector<std::string> planner = {bin.planner, "--config", o.team_file, "--max-duration-s",
                                      std::to_string(static_cast<int>(o.timeout_s))};
  planner.insert(planner.end(), o.planner_args.begin(), o.planner_args.end());
  return planner;
}

// Notes on `err` and in the timeline every process that ended since the last look.
void NoteEnded(ProcessGroup* procs, Timeline* timeline, std::ostream& err) {
  for (const std::string& name : procs->Reap()) {
    err << "haul-launch: " << name << " ended: " << procs->Find(name)->Describe() << "\n";
    timeline->Add("ended " + name + " " + procs->Find(name)->Describe());
  }
}

// The mission is over when its (last) planner has ended, or the plant has.
bool MissionOver(const ProcessGroup& procs, const Schedule& schedule) {
  const Child* planner = procs.Find("haul-planner");
  if (planner != nullptr && !planner->running && !schedule.Pending("haul-planner")) return true;
  return !procs.Find("haul-sim")->running;
}

// Waits for the planner to end the mission, the timeout, a signal, or the plant to die, playing
// the schedule meanwhile.
void WaitForMission(const Options& o, ProcessGroup* procs, PlanLog* plan, Schedule* schedule,
                    Timeline* timeline, SteadyClock::time_point start, std::ostream& err) {
  auto last_progress = start;
  const StopSignal& stop = StopSignal::Install();
  while (!stop.Requested()) {
    const double elapsed = std::chrono::duration<double>(SteadyClock::now() - start).count();
    schedule->PlayDue(elapsed, procs, timeline, err);
    NoteEnded(procs, timeline, err);
    if (MissionOver(*procs, *schedule)) return;
    if (elapsed > o.timeout_s) {
      err << "haul-launch: mission not over after " << o.timeout_s << " s: stopping\n";
      return;
    }
    if (SteadyClock::now() - last_progress > std::chrono::seconds(5)) {
      last_progress = SteadyClock::now();
      std::lock_guard<std::mutex> lock(plan->mutex);
      err << "haul-launch: t = " << static_cast<int>(elapsed) << " s, " << plan->solve_ms.size()
          << " solves, planner: " << plan->last_detail << "\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void StopTeam(const TeamConfig& team, const std::vector<std::string>& extras, ProcessGroup* procs,
              Timeline* timeline) {
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // last truth rows
  procs->Stop({"haul-planner"}, 3.0);
  procs->Stop(extras, 3.0);
  procs->Stop(AgentNames(team), 3.0);  // while the controllers still listen to their stop frames
  procs->Stop({"haul-mocap-bridge"}, 3.0);
  procs->Stop({"haul-sim"}, 3.0);
  for (const Child& c : procs->children()) {
    if (c.stop_sent || c.killed) timeline->Add("stopped " + c.name + " " + c.Describe());
  }
}

// How each process ended, into `r`.
void CollectProcesses(const ProcessGroup& procs, RunOutcome* r) {
  const Child* planner = procs.Find("haul-planner");
  if (planner != nullptr) {
    r->planner_exit = planner->term_signal == 0 ? planner->exit_code : -planner->term_signal;
  }
  r->processes = procs.children();
  for (const Child& c : r->processes) r->any_crashed = r->any_crashed || c.Crashed();
}

// What haul-planner plans with: the last --method among the planner's arguments, else the team
// file's planner.method.
std::string PlanningMethod(const TeamConfig& team, const std::vector<std::string>& planner_args) {
  std::string method = team.planner.method;
  for (size_t i = 0; i + 1 < planner_args.size(); ++i) {
    if (planner_args[i] == "--method") method = planner_args[i + 1];
  }
  return method;
}

// The run's figures from the ground truth, the planner's statuses and the traces, into `r`.
void MeasureRun(const TeamConfig& team, const std::string& logs, PlanLog* plan, RunOutcome* r) {
  r->truth = LoadTruth(logs + "/truth.csv", team);
  r->metrics = ComputeRunMetrics(team, r->truth);
  {
    std::lock_guard<std::mutex> lock(plan->mutex);
    r->solve_ms = plan->solve_ms;
    r->tick_ms = plan->tick_ms;
  }
  std::vector<std::string> traces;
  for (const RobotConfig& rc : team.robots) {
    if (!IsRos2(rc)) traces.push_back(logs + "/agent_" + std::to_string(rc.id) + "_trace.csv");
  }
  r->latency = ReadLatencyBreakdown(logs + "/mocap_trace.csv", traces);
  r->e2e_ms = r->latency.e2e_ms;
}

TeamRunResult ResultOf(const RunOutcome& r, const Timeline& timeline) {
  TeamRunResult result;
  result.bus = r.bus;
  result.metrics = r.metrics;
  result.truth = r.truth;
  result.planner_exit = r.planner_exit;
  result.any_crashed = r.any_crashed;
  for (const Child& c : r.processes) {
    result.processes.push_back(
        {c.name, c.instance, c.Describe(), c.Crashed(), c.killed_by_schedule});
  }
  result.timeline = timeline.entries;
  result.e2e_ms = r.e2e_ms;
  result.method = r.method;
  result.solve_ms = r.solve_ms;
  result.summary = SummaryTable(r);
  return result;
}

}  // namespace

TeamRunResult RunTeam(const TeamRun& o, std::ostream& err) {
  const TeamConfig team = LoadRunTeam(o.team_file);
  const std::string logs = o.out_dir + "/logs";
  MakeDirs(logs);
  const Binaries bin = FindBinaries(o, team);
  RunOutcome r;
  r.scenario = Stem(o.scenario_file);
  r.method = PlanningMethod(team, o.planner_args);
  r.bus = ChooseBus(o.bus);
  err << "haul-launch: " << team.robots.size() << " robots on " << r.bus << ", logs in " << logs
      << "\n";
  StopSignal::Install();  // SIGINT/SIGTERM end the mission early; the team is stopped as usual
  PlanLog plan;
  dds::Participant participant(ParticipantOptionsFor(team, dds::kMonitorRole, "haul-launch"));
  msg::Subscriber<msg::PlanStatus> plan_sub(
      participant, [&plan](const msg::PlanStatus& s) { RecordPlanStatus(s, &plan); });
  ProcessGroup procs;
  Timeline timeline;
  const auto start = SteadyClock::now();
  Schedule schedule(o, StartTeam(o, team, bin, r.bus, logs, &procs, &timeline), logs);
  WaitForMission(o, &procs, &plan, &schedule, &timeline, start, err);
  StopTeam(team, schedule.ExtraNames(), &procs, &timeline);
  CollectProcesses(procs, &r);
  MeasureRun(team, logs, &plan, &r);
  WriteTextFile("--out", o.out_dir + "/metrics.json", MetricsJson(team, r));
  WriteTextFile("--out", o.out_dir + "/paths.svg", PathsSvg(team, r));
  WriteTextFile("--out", o.out_dir + "/latency.svg", LatencyPicture(r));
  return ResultOf(r, timeline);
}

namespace {

int RunLaunch(const Options& o, std::ostream& out, std::ostream& err) {
  const TeamRunResult r = RunTeam(o, err);
  out << r.summary << "report: " << o.out_dir << "\n";
  return (r.planner_exit == 0 && r.metrics.reached_goal && !r.any_crashed) ? 0 : 1;
}

}  // namespace

int Launch(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Options o;
  Flags flags = LaunchFlags(&o);
  try {
    if (!flags.Parse(args)) {
      out << LaunchUsage();
      return kExitOk;
    }
    return RunLaunch(o, out, err);
  } catch (const UsageError& e) {
    err << "haul-launch: " << e.what() << "\n(see haul-launch --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "haul-launch: " << e.what() << "\n";
    return kExitRuntime;
  }
}

}  // namespace haul::bench
