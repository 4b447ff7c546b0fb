#pragma once
// haul-sim's events log (--events-log FILE): one JSON object per line, written by haul-sim and
// read by haul-launch and haul-drill through this header only.
//
//   {"t_s": 0.000, "kind": "start", "wall_ns": 1766374800123456789}
//   {"t_s": 1.000, "kind": "event", "type": "controller_error", "robot": 2, "side": "left", "node": 3}
//   {"t_s": 4.011, "kind": "watchdog_expired", "robot": 1, "side": "left", "node": 1, "timeout_s": 0.5}
//
// t_s is the simulator's time (s since its start); the first line, kind "start", says when that
// was on CLOCK_REALTIME (wall_ns), so other processes' logs can be put on the simulator's time.
// Kinds: start, event and event_end (with "type": the scenario event's), controller_silent,
// controller_back, axis_state, axis_error, watchdog_expired, obstacle_entered, obstacle_left,
// stalled (the simulator's own loop ran late).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace haul::sim {

struct SimEvent {
  double t_s = 0.0;
  std::string kind;
  // The event's other keys in order; values as text (numbers as written, names).
  std::vector<std::pair<std::string, std::string>> fields;

  // The value of `key`, "" when the event has none.
  std::string Field(const std::string& key) const;
  // As people read it: "event controller_error robot=2 side=left node=3" (the type bare).
  std::string Text() const;
};

// One line of the log, with the newline. A value that is a plain decimal number is written as a
// JSON number, anything else as a JSON string.
std::string EventJsonLine(const SimEvent& event);

struct EventsLog {
  int64_t start_wall_ns = 0;  // 0: the file has no start line (yet)
  std::vector<SimEvent> events;  // in file order, the start line excluded
};

// Reads an events log (a file still being written: a torn last line is left for later).
// Throws std::runtime_error naming the file and the line for a line that is not an event.
EventsLog ReadEventsLog(const std::string& path);

// Only the start line's wall_ns (0 while the file has none yet): for a reader that polls the log
// of a simulator that is starting.
int64_t ReadEventsLogStart(const std::string& path);

}  // namespace haul::sim
