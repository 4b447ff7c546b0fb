// haul-drill: running drills (RunTeam plays the team and the faults while the drill watches,
// drill_watch.h) and the command line.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <vector>

#include "drill_files.h"
#include "drill_measure.h"
#include "drill_watch.h"
#include "flags.h"
#include "launch_options.h"
#include "haul/bench/drill.h"
#include "haul/common/process.h"
#include "haul/common/yaml_config.h"
#include "haul/sim/events_log.h"

#ifndef HAUL_DRILL_DIR
#define HAUL_DRILL_DIR "tests/drills"
#endif

namespace haul::bench {
namespace {

using internal::BusRecorder;
using internal::ExeDir;
using internal::Observer;

struct Cli {
  std::vector<std::string> drills;  // files
  bool list = false;
  std::string out_dir, json_file, bus, team_file, scenario_file, bin_dir;
  std::string dir = HAUL_DRILL_DIR;
};

// What the command line names before the drill files are found.
struct CliRequest {
  Cli cli;
  bool all = false;
  std::vector<std::string> names;
};

Flags DrillFlags(CliRequest* r) {
  Cli& c = r->cli;
  Flags flags("haul-drill", "(--all | --drill NAME ... | --list) [options]");
  flags.Switch("--all", &r->all, "every drill in the drill folder")
      .Texts("--drill", "NAME", &r->names,
             "one drill (a name in the folder, or a path to a drill file); repeatable")
      .Switch("--list", &c.list, "list the drills and what each does, run nothing")
      .Text("--dir", "DIR", &c.dir, "the drill folder (default: the source tree's tests/drills)")
      .Text("--out", "DIR", &c.out_dir,
            "reports: DIR/<drill>/ with the launcher's report (metrics.json, paths.svg,\n"
            "logs/), the run's team.yaml and scenario.yaml, timeline.log and drill.json\n"
            "(default: /tmp/haul-drill-<pid>)")
      .Text("--json", "FILE", &c.json_file,
            "write the results as a JSON list of objects: drill, passed, missed,\n"
            "detect_s, safe_s, recover_s, distance_to_goal_m, min_clearance_m,\n"
            "max_inter_robot_error_m, and more figures (null: not measured)")
      .Text("--bus", "SPEC", &c.bus,
            "the CAN bus: unixbus:NAME (default: a fresh userspace bus per drill) or\n"
            "socketcan:IFACE (e.g. socketcan:vcan0)")
      .Text("--team", "FILE", &c.team_file, "run every drill on this team file instead of its own ...")
      .Text("--scenario", "FILE", &c.scenario_file,
            "... with this scenario (e.g. the rate-reduced user-mode Linux pair); the\n"
            "drills' overrides, events and criteria apply on top")
      .Text("--bin-dir", "DIR", &c.bin_dir,
            "where the haul binaries are (default: the build tree, then PATH)");
  return flags;
}

// The drill files the request names, and the checks between flags.
Cli ResolveDrills(CliRequest r) {
  Cli& c = r.cli;
  if (c.list || r.all) {
    c.drills = ListDrillFiles(c.dir);
    if (c.drills.empty()) throw UsageError("no drill files (*.yaml) in " + c.dir);
  }
  for (const std::string& n : r.names) {
    const bool path = n.find('/') != std::string::npos || n.find(".yaml") != std::string::npos;
    const std::string file = path ? n : c.dir + "/" + n + ".yaml";
    if (access(file.c_str(), R_OK) != 0) {
      throw UsageError("--drill " + n + ": no drill file " + file + " (haul-drill --list)");
    }
    if (!r.all) c.drills.push_back(file);
  }
  if (c.drills.empty()) throw UsageError("say which drills: --all, --drill NAME or --list");
  if (!c.team_file.empty() && c.scenario_file.empty()) {
    throw UsageError("--team needs --scenario too (a team and scenario pair)");
  }
  if (c.team_file.empty() && !c.scenario_file.empty()) {
    throw UsageError("--scenario needs --team too (a team and scenario pair)");
  }
  return c;
}

// The simulator's events log (haul/sim/events_log.h) as drill events on its time; returns when
// its time 0 was on the wall clock.
int64_t ReadSimEvents(const std::string& path, std::vector<DrillEvent>* events,
                      std::vector<uint32_t>* removed) {
  const sim::EventsLog log = sim::ReadEventsLog(path);
  for (const sim::SimEvent& e : log.events) {
    events->push_back({e.t_s, "sim", e.Text()});  // markers match "sim:<text>"
    if (e.kind == "event" && e.Field("type") == "robot_removed") {
      removed->push_back(static_cast<uint32_t>(std::stoul(e.Field("robot"))));
    }
  }
  return log.start_wall_ns;
}

std::string EventsText(const std::vector<DrillEvent>& events) {
  std::string text;
  char stamp[32];
  for (const DrillEvent& e : events) {
    std::snprintf(stamp, sizeof(stamp), "%9.3f ", e.t_s);
    text += stamp + e.source + ": " + e.what + "\n";
  }
  return text;
}

// The run of the team a drill asks for: its files, its process faults and its rogue writer.
TeamRun DrillTeamRun(const Cli& cli, const DrillSpec& spec, const std::string& team_file,
                     const std::string& scenario_file, const std::string& bus,
                     const std::string& out_dir) {
  TeamRun run;
  run.team_file = team_file;
  run.scenario_file = scenario_file;
  run.out_dir = out_dir;
  run.bus = bus;
  run.bin_dir = cli.bin_dir;
  run.timeout_s = spec.timeout_s;
  run.planner_start_s = spec.planner_start_s;
  for (const DrillProcessAction& a : spec.processes) {
    run.actions.push_back(
        {a.action == "kill" ? ScheduledAction::Kind::kKill : ScheduledAction::Kind::kRestart,
         a.time_s, a.process});
  }
  if (spec.rogue) {
    const std::string rogue = (cli.bin_dir.empty() ? ExeDir() : cli.bin_dir) + "/haul-drill-rogue";
    char rate[32], duration[32];
    std::snprintf(rate, sizeof(rate), "%g", spec.rogue->rate_hz);
    std::snprintf(duration, sizeof(duration), "%g", spec.rogue->duration_s);
    run.extras.push_back(
        {"haul-drill-rogue",
         {rogue, "--config", team_file, "--robot", std::to_string(spec.rogue->robot), "--rate-hz",
          rate, "--duration-s", duration, "--report", out_dir + "/logs/rogue.json"}});
    run.actions.push_back({ScheduledAction::Kind::kStart, spec.rogue->time_s, "haul-drill-rogue"});
  }
  return run;
}

// The simulator's time of a wall-clock instant: s since its time 0 (events log, else the
// launcher's start of haul-sim).
struct SimClock {
  int64_t zero_wall_ns = 0;
  double At(int64_t wall_ns) const { return static_cast<double>(wall_ns - zero_wall_ns) * 1e-9; }
};

// The simulator's events log, the launcher's timeline and what the drill saw on DDS, merged on
// the simulator's time; returns that clock.
SimClock RecordEvents(const std::string& logs, const TeamRunResult& result,
                      const Observer& observer, DrillRecord* record) {
  SimClock clock{ReadSimEvents(logs + "/events.log", &record->events, &record->removed)};
  for (const TimelineEntry& e : result.timeline) {
    if (clock.zero_wall_ns == 0 && e.what == "start haul-sim") clock.zero_wall_ns = e.wall_ns;
  }
  for (const TimelineEntry& e : result.timeline) {
    record->events.push_back({clock.At(e.wall_ns), "launcher", e.what});
    if (e.what == "start haul-planner" && !std::isfinite(record->planner_started_s)) {
      record->planner_started_s = clock.At(e.wall_ns);
    }
  }
  for (const Observer::WallEvent& e : observer.events()) {
    record->events.push_back({clock.At(e.wall_ns), e.source, e.what});
  }
  std::stable_sort(record->events.begin(), record->events.end(),
                   [](const DrillEvent& a, const DrillEvent& b) { return a.t_s < b.t_s; });
  return clock;
}

// Everything the run recorded, into `record` (whose team is set).
void RecordRun(const std::string& logs, const TeamRunResult& result, const Observer& observer,
               const BusRecorder& recorder, DrillRecord* record) {
  const SimClock clock = RecordEvents(logs, result, observer, record);
  for (const Observer::Tick& t : observer.ticks()) {
    record->commands.push_back({clock.At(t.created_ns), t.stop});
  }
  for (const BusRecorder::Setpoint& p : recorder.setpoints()) {
    record->setpoints.push_back({clock.At(p.wall_ns), p.node, p.vel});
  }
  for (int64_t ns : observer.mocap()) record->mocap_t_s.push_back(clock.At(ns));
  record->truth = result.truth;
  record->planner_exit = result.planner_exit;
  record->processes = result.processes;
  record->agent_counts = observer.agent_counts();
  record->rogue = ReadRogueReport(logs + "/rogue.json");
}

DrillReport RunDrill(const Cli& cli, DrillSpec spec, const std::string& bus, std::ostream& err) {
  const auto wall_start = std::chrono::steady_clock::now();
  DrillReport report;
  report.drill = spec.name;
  report.out_dir = cli.out_dir + "/" + spec.name;
  if (!cli.team_file.empty()) {
    spec.team_file = cli.team_file;
    spec.scenario_file = cli.scenario_file;
  }
  if (system(("mkdir -p '" + report.out_dir + "'").c_str()) != 0) {
    throw std::runtime_error("cannot create " + report.out_dir);
  }
  const auto [team_file, scenario_file] = WriteDrillFiles(spec, report.out_dir);
  ResolveCriteria(DrillVariables(team_file, scenario_file), &spec);
  DrillRecord record;
  record.team = LoadTeamConfig(team_file);
  const TeamRun run = DrillTeamRun(cli, spec, team_file, scenario_file, bus, report.out_dir);

  Observer observer(record.team);
  BusRecorder recorder(bus);
  const TeamRunResult result = RunTeam(run, err);
  recorder.Stop();
  RecordRun(report.out_dir + "/logs", result, observer, recorder, &record);

  report.measures = MeasureDrill(spec, record);
  report.verdict = JudgeDrill(spec, record, report.measures);
  report.measures.notes.push_back("haul-planner exit " + std::to_string(result.planner_exit) +
                                  "; " + std::to_string(recorder.frames()) +
                                  " CAN frames heard by the drill");
  report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // The run's timeline, and the drill's own report next to the launcher's.
  WriteTextFile("--out", report.out_dir + "/timeline.log", EventsText(record.events));
  WriteTextFile("--out", report.out_dir + "/drill.json", DrillJson({report}));
  return report;
}

}  // namespace

std::string DrillUsage() {
  CliRequest r;
  return DrillFlags(&r)
      .Footer("\nFailure-injection drills: each drill file (tests/drills/*.yaml) names a team and\n"
              "scenario, a fault (simulator events, process kills and restarts, a rogue DDS writer)\n"
              "and pass criteria. haul-drill runs each one end to end through the real processes\n"
              "(haul-launch's run: haul-sim, one haul-agent per robot, haul-mocap-bridge,\n"
              "haul-planner), one after the other, watches DDS and the CAN bus, measures from the\n"
              "simulator's ground truth and logs, and prints a table: drill, verdict, time to\n"
              "detect, to the safe state, to recover, final distance to the goal, minimum obstacle\n"
              "clearance, maximum inter-robot error. A failing drill names the criteria it missed.\n"
              "\nExit status: 0 when every drill run passed, 1 when one failed, 2 for bad arguments\n"
              "or a bad drill file (the message names the file, the key and the value).\n")
      .Usage();
}

namespace {

// Runs specs[k] and prints its progress lines. A drill file the run finds bad throws
// ConfigError or UsageError (naming the file); a run that fails is a failed report.
DrillReport RunListed(const Cli& cli, const std::vector<DrillSpec>& specs, size_t k,
                      std::ostream& out, std::ostream& err) {
  const std::string bus = !cli.bus.empty() ? cli.bus
                                           : "unixbus:haul-drill-" + std::to_string(getpid()) +
                                                 "-" + std::to_string(k + 1);
  out << "[" << k + 1 << "/" << specs.size() << "] " << specs[k].name << ": "
      << specs[k].description << "\n";
  out.flush();
  DrillReport r;
  try {
    r = RunDrill(cli, specs[k], bus, err);
  } catch (const ConfigError&) {
    throw;
  } catch (const UsageError& e) {
    throw UsageError(specs[k].file + ": " + e.what());
  } catch (const std::exception& e) {
    r.drill = specs[k].name;
    r.verdict.missed.push_back(std::string("run: ") + e.what());
  }
  out << "[" << k + 1 << "/" << specs.size() << "] " << r.drill << ": "
      << (r.verdict.passed ? "PASS" : "FAIL") << " in " << static_cast<int>(r.wall_s) << " s ("
      << r.out_dir << ")\n";
  for (const std::string& n : r.measures.notes) out << "    " << n << "\n";
  for (const std::string& m : r.verdict.missed) out << "    missed " << m << "\n";
  out.flush();
  return r;
}

// The drills the command line names, loaded; false after --help.
bool LoadRequest(const std::vector<std::string>& args, Cli* cli, std::vector<DrillSpec>* specs,
                 std::ostream& out) {
  CliRequest request;
  Flags flags = DrillFlags(&request);
  if (!flags.Parse(args)) {
    out << DrillUsage();
    return false;
  }
  *cli = ResolveDrills(request);
  for (const std::string& f : cli->drills) specs->push_back(LoadDrill(f));
  return true;
}

}  // namespace

int DrillMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Cli cli;
  std::vector<DrillSpec> specs;
  std::vector<DrillReport> reports;
  int status = kExitOk;
  try {
    if (!LoadRequest(args, &cli, &specs, out)) return kExitOk;
    if (cli.list) {
      for (const DrillSpec& s : specs) {
        out << s.name << "  (" << s.file << ")\n    " << s.description << "\n";
      }
      return kExitOk;
    }
    if (cli.out_dir.empty()) cli.out_dir = "/tmp/haul-drill-" + std::to_string(getpid());
    const StopSignal& stop = StopSignal::Install();
    for (size_t k = 0; k < specs.size() && !stop.Requested(); ++k) {
      reports.push_back(RunListed(cli, specs, k, out, err));
      if (!reports.back().verdict.passed) status = kExitRuntime;
    }
    if (stop.Requested()) {  // a signal ends the drill running now and the ones after it
      err << "haul-drill: stopped by a signal after " << reports.size() << " of " << specs.size()
          << " drills\n";
      status = kExitRuntime;
    }
  } catch (const UsageError& e) {
    err << "haul-drill: " << e.what() << "\n(see haul-drill --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {  // a bad drill file (ConfigError) and the like
    err << "haul-drill: " << e.what() << "\n";
    return kExitUsage;
  }
  out << "\n" << DrillTable(reports);
  if (!cli.json_file.empty()) WriteTextFile("--json", cli.json_file, DrillJson(reports));
  out << "reports: " << cli.out_dir << "\n";
  return status;
}

}  // namespace haul::bench
