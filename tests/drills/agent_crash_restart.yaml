# One agent is killed outright and restarted 1 s later (systemd's RestartSec=1). Meanwhile its
# controllers' watchdog stops its wheels and latches AXIS_ERROR_WATCHDOG_TIMER_EXPIRED; the
# restarted agent clears that error and re-arms its axes. The planner (on_robot_loss: wait)
# stops the team when the robot's status stops, waits for it to be back, re-measures the
# formation and goes on with all four.
drill: agent_crash_restart
description: one agent SIGKILLed and restarted as systemd would; it re-arms its axes and the mission completes with all robots
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 120
team_overrides:
  planner.on_robot_loss: wait
processes:
  - {time_s: 12.0, action: kill, process: haul-agent-3}
  - {time_s: 13.0, action: restart, process: haul-agent-3}
measure:
  detect: planner:recover
  safe: commanded_stop
  safe_robots: [1, 2, 4]
  recover: planner:running
criteria:
  outcome: goal
  max_distance_to_goal_m: 0.02
  max_detect_s: robot_status_timeout_s + 2 * planner_tick_s
  watchdog_stop: {robot: 3, max_s: watchdog_timeout_s + 0.3}
  rearmed: {robot: 3}
  collision_free: true
  no_crash: true
