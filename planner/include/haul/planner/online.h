#pragma once
// The online receding-horizon loop of haul-planner, free of DDS, threads and real time.
//
//   haul::planner::OnlineController controller(team_config);
//   while (!controller.done()) {
//     const OnlineOutputs out = controller.Tick(now, inputs);  // once per control period
//     publish out.commands, out.status; log out.events;
//   }
//   return controller.exit_code();
//
// The payload pose is the payload's own mocap body (planar world frame W, yaw about z), so it
// stays measured whichever robot is lost. Each tick reads the latest mocap frame and the latest
// RobotStatus of every robot, with the monotonic times they arrived, and returns one
// RobotCommand per robot still in the team, a PlanStatus, and log lines for what changed.
//
// States (named stopping tests in OnlineController::Tick):
//   kWaitForTeam    every configured mocap body tracked and every robot's status healthy, within
//                   planner.start_timeout_s; else kStopped, exit 3, naming what is missing.
//   kCheckFormation the robots' offsets in the payload frame, measured from mocap, must match
//                   the configured formation within formation_tolerance_m (formation: auto takes
//                   the measured offset); else kStopped, exit 2, naming the robot and distance.
//                   The measured offsets are the formation from then on.
//   kRunning        re-plan every tick from the measured payload pose (the shrinking first
//                   interval of sim::RunMission's continuous loop) and execute the first control
//                   pivot-then-translate, closed loop on the measured robot poses.
//   kHold           mocap older than mocap_timeout_s, or a body not tracked: every robot gets
//                   STOP each tick; back to kRunning when fresh frames return.
//   kRecover        a robot was lost and on_robot_loss is replan: STOP for goal_hold_s, drop the
//                   robot, re-measure the remaining formation from mocap, re-plan from the
//                   measured pose. With on_robot_loss wait: STOP (at least goal_hold_s) until
//                   every robot is healthy and ready again (its agent restarted), then
//                   re-measure and re-plan with all of them; not back within start_timeout_s:
//                   kStopped, exit 3.
//   kGoal           the centroid is within goal_tolerance_m: STOP for goal_hold_s, then done
//                   with exit 0.
//   kStopped        a fault (a robot lost with on_robot_loss: stop, the planner failing
//                   max_failed_solves times in a row, a start timeout) or Abort(): STOP for
//                   goal_hold_s, then done (silence).
// A robot is lost when its status is older than robot_status_timeout_s (liveliness of the
// status writer has a 0.3 s lease, so this is also how a dead agent shows), or it reports
// AgentState::kFault or any fault bit other than kFaultCommandStale and kFaultBadCommand (a
// rejected command, e.g. one that expired on a slow link, is not the robot's fault).
//
// Commands: created_at_ns / expires_ns on the wall clock passed in (expires = created +
// command_expiry_s, so a stuck planner's commands die at the agent), sequence numbers that grow
// by one per robot per command, source_frame_number = the mocap frame used.
//
// Nothing here throws after construction; the constructor throws std::invalid_argument naming
// the bad field when the configuration cannot make a planner.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "haul/common/process.h"  // the exit codes every program shares
#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "haul/planner/formation.h"
#include "haul/planner/planner.h"

namespace haul::planner {

enum class OnlineState {
  kWaitForTeam,
  kCheckFormation,
  kRunning,
  kHold,
  kRecover,
  kGoal,
  kStopped,
};
const char* ToString(OnlineState state);  // "wait_for_team", "check_formation", ...

// Exit codes of haul-planner, decided by the controller.
inline constexpr int kExitGoal = haul::kExitOk;
inline constexpr int kExitFailure = haul::kExitRuntime;
inline constexpr int kExitConfig = haul::kExitUsage;  // usage, config, or a formation that disagrees
inline constexpr int kExitFault = 3;   // mission stopped by a fault; the team was stopped

struct MocapInput {
  bool has_frame = false;
  msg::MocapFrame frame;
  int64_t received_ns = 0;  // monotonic
  int64_t received_wall_ns = 0;  // the same moment on the wall clock (latency tracing)
};

struct RobotStatusInput {
  msg::RobotStatus status;
  int64_t received_ns = 0;  // monotonic
};

struct OnlineInputs {
  MocapInput mocap;
  std::map<uint32_t, RobotStatusInput> statuses;  // latest per robot id; absent: never heard
};

struct OnlineTime {
  int64_t mono_ns = 0;  // for timeouts and the plan's clock
  int64_t wall_ns = 0;  // for message stamps and command expiry
};

struct OnlineOutputs {
  std::vector<msg::RobotCommand> commands;  // one per robot in the team; empty: silence
  msg::PlanStatus status;
  std::vector<std::string> events;  // state changes and their reasons, for the log
};

// Execution tuning not in the team file.
struct ExecutionOptions {
  // The payload is rotated (robots on their tangents, arcs) before translating when its yaw
  // differs from the plan's final yaw by more than this; the rotation ends below half of it.
  double rotation_threshold_rad = 0.1;
  // While driving, a robot whose heading error grows beyond this multiple of
  // heading_tolerance_rad stops the team to pivot again (hysteresis against chatter).
  double realign_factor = 3.0;
  double min_speed_mps = 1e-3;        // slower controls are not executed (robots STOP)
  double pivot_speed_fraction = 0.5;  // pivot yaw rate limit: this share of the wheel limit
  int max_failed_solves = 25;         // consecutive unusable solves before stopping
  bool IsValid(std::string* error) const;
};

// The planner options haul-planner uses for a team file: the preset's noise and tolerances,
// Ts = step_time_s, the team's speed limits, and a solver time budget of half a control period.
FactorGraphOptions PlannerOptionsFromConfig(const TeamConfig& config,
                                            const std::vector<RobotSpec>& robots);
// One RobotSpec per configured robot, with its configured offset (0, 0 for formation: auto).
std::vector<RobotSpec> RobotSpecsFromConfig(const TeamConfig& config);

class OnlineController {
 public:
  // `config` must have passed haul::Validate. Throws std::invalid_argument naming the field.
  explicit OnlineController(const TeamConfig& config, const ExecutionOptions& execution = {});
  ~OnlineController();
  OnlineController(const OnlineController&) = delete;
  OnlineController& operator=(const OnlineController&) = delete;

  // Solves the configured mission a few times on a scratch planner (from 1 m before the goal),
  // so the first real solve does not pay for first use (allocations, page faults, Ceres' set-up:
  // several times a warm solve, and far more under user-mode Linux). Leaves the controller as it
  // was. Returns the time taken, ms.
  double WarmUp();
  OnlineOutputs Tick(const OnlineTime& now, const OnlineInputs& inputs);
  // Ends the mission from outside (a signal, a time limit): the next ticks send STOP for
  // goal_hold_s, then done() with `exit_code` and `why`. No effect once stopping or done.
  void Abort(int exit_code, const std::string& why);

  OnlineState state() const;
  bool done() const;                        // nothing more to send; the process may exit
  int exit_code() const;                    // valid once done()
  const std::string& exit_message() const;  // one line: why it ended
  std::vector<uint32_t> team() const;       // ids of the robots still in the team
  std::vector<Vec2> formation() const;      // their offsets in the payload frame (m)
  int solves() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haul::planner
