// haul-launch's fault schedule (launch_schedule.h).
#include "launch_schedule.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <utility>

#include "haul/sim/events_log.h"

namespace haul::bench::internal {

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Schedule::Schedule(const TeamRun& run, std::vector<std::string> planner_argv,
                   const std::string& logs)
    : logs_(logs) {
  actions_ = run.actions;
  extras_ = run.extras;
  extras_.push_back({"haul-planner", std::move(planner_argv)});
  actions_.push_back({ScheduledAction::Kind::kStart, run.planner_start_s, "haul-planner"});
  std::stable_sort(
      actions_.begin(), actions_.end(),
      [](const ScheduledAction& a, const ScheduledAction& b) { return a.at_s < b.at_s; });
}

void Schedule::ReadSimStart() {
  if (sim_start_wall_ns_ != 0) return;
  sim_start_wall_ns_ = sim::ReadEventsLogStart(logs_ + "/events.log");
}

bool Schedule::Play(const ScheduledAction& a, ProcessGroup* procs, Timeline* timeline) {
  bool done = false;
  switch (a.kind) {
    case ScheduledAction::Kind::kKill:
      done = procs->Kill(a.process);
      if (done) timeline->Add("kill " + a.process);
      break;
    case ScheduledAction::Kind::kRestart:
      done = procs->Restart(a.process);
      if (done) timeline->Add("restart " + a.process);
      break;
    case ScheduledAction::Kind::kStart:
      for (const ExtraProcess& x : extras_) {
        if (x.name != a.process) continue;
        procs->Start(x.name, x.argv, logs_ + "/" + x.name + ".log");
        timeline->Add("start " + x.name);
        done = true;
      }
      break;
  }
  return done;
}

void Schedule::PlayDue(double launcher_s, ProcessGroup* procs, Timeline* timeline,
                       std::ostream& err) {
  ReadSimStart();
  double elapsed_s = launcher_s;
  if (sim_start_wall_ns_ != 0) {
    elapsed_s = static_cast<double>(WallNs() - sim_start_wall_ns_) * 1e-9;
  } else if (launcher_s < 10.0) {
    return;  // haul-sim has not started its clock yet
  }
  while (next_ < actions_.size() && actions_[next_].at_s <= elapsed_s) {
    const ScheduledAction& a = actions_[next_++];
    const bool done = Play(a, procs, timeline);
    const char* verb = a.kind == ScheduledAction::Kind::kKill      ? "kill"
                       : a.kind == ScheduledAction::Kind::kRestart ? "restart"
                                                                   : "start";
    err << "haul-launch: t = " << std::fixed << std::setprecision(2) << elapsed_s
        << std::defaultfloat << " s: " << verb << " " << a.process
        << (done ? "" : " (not possible: not running / never started / unknown)") << "\n";
  }
}

bool Schedule::Pending(const std::string& name) const {
  for (size_t k = next_; k < actions_.size(); ++k) {
    if (actions_[k].process == name) return true;
  }
  return false;
}

std::vector<std::string> Schedule::ExtraNames() const {
  std::vector<std::string> names;
  for (const ExtraProcess& x : extras_) {
    if (x.name != "haul-planner") names.push_back(x.name);
  }
  return names;
}

}  // namespace haul::bench::internal
