# haul-planner is killed outright (SIGKILL) and restarted 1 s later (systemd's RestartSec=1).
# With no fresh command, every agent ramps its wheels to zero: its last command expires
# (command_expiry_s) or times out (cmd_timeout_s), then the wheels ramp down within stop_ramp_s;
# the bound is the agent's contract, cmd_timeout_s + one agent period + stop_ramp_s, measured on
# the CAN bus (every Set_Input_Vel zero). The restarted planner waits for the team, checks the
# formation and plans from the measured poses.
# Recovery (planner:running) is timed by the restarted planner's own PlanStatus::state_since, not
# by when the drill heard it: the restarted planner runs about 0.1 s after its start and the
# drill's reader can match its writer later than that on a loaded host; timed on arrival, the
# wheels were already turning again before the "recovery" and safe_s read "not measured" (CI,
# load_short_test, 2026-12-18).
drill: planner_crash
description: haul-planner SIGKILLed mid-run; every agent ramps its wheels to zero within its command timeout (plus its stop ramp); a restarted planner picks up from the measured poses and completes the mission
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 120
processes:
  - {time_s: 12.0, action: kill, process: haul-planner}
  - {time_s: 13.0, action: restart, process: haul-planner}
measure:
  detect: agent:stale
  safe: setpoints_zero
  recover: planner:running
criteria:
  outcome: goal
  max_distance_to_goal_m: 0.02
  max_detect_s: cmd_timeout_s + agent_tick_s
  max_safe_s: cmd_timeout_s + agent_tick_s + stop_ramp_s
  collision_free: true
  no_crash: true
