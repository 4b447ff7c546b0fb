#pragma once
// haul-launch's fault schedule: the scheduled kills, restarts and extra processes of a run
// (TeamRun::actions), played on haul-sim's clock, and the launcher's timeline of what it did.
// Internal to haul_launch.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "haul/bench/launch.h"
#include "launch_processes.h"

namespace haul::bench::internal {

// The wall clock (CLOCK_REALTIME), ns since the Unix epoch.
int64_t WallNs();

// The launcher's own record of what it did, for TeamRunResult::timeline.
struct Timeline {
  std::vector<TimelineEntry> entries;
  void Add(const std::string& what) { entries.push_back({WallNs(), what}); }
};

// Plays the scheduled actions as they fall due, in order of time. Times are on haul-sim's
// clock (its events log's first line: time 0 on the wall clock), so a kill and a simulator
// event scheduled for the same time happen together however long haul-sim took to start; on
// the launcher's (since it started haul-sim) only if that line does not come within 10 s.
class Schedule {
 public:
  // `run`'s actions and extras, plus the start of haul-planner (`planner_argv`) at
  // run.planner_start_s; `logs` holds haul-sim's events.log and gets the extras' logs.
  Schedule(const TeamRun& run, std::vector<std::string> planner_argv, const std::string& logs);

  // Plays every action due at `launcher_s` (s since haul-sim was started), noting each in the
  // timeline and on `err`.
  void PlayDue(double launcher_s, ProcessGroup* procs, Timeline* timeline, std::ostream& err);

  // True while an action for `name` is still to come (the mission is not over if its planner
  // is to be restarted).
  bool Pending(const std::string& name) const;
  // The extra processes' names (not haul-planner's).
  std::vector<std::string> ExtraNames() const;

 private:
  // Reads haul-sim's time 0 from its events log's first line ("0.000 start wall_ns=...")
  // until it has been written.
  void ReadSimStart();
  // Plays one action; false when it was not possible (not running, never started, unknown).
  bool Play(const ScheduledAction& a, ProcessGroup* procs, Timeline* timeline);

  std::string logs_;
  std::vector<ScheduledAction> actions_;
  std::vector<ExtraProcess> extras_;
  size_t next_ = 0;
  int64_t sim_start_wall_ns_ = 0;
};

}  // namespace haul::bench::internal
