# One agent is killed outright (SIGKILL) mid-run and the failed robot is taken out from under
# the payload (as the paper's operators removed theirs). The planner detects the loss by the
# status age (robot_status_timeout_s, below the RobotStatus writer's 0.3 s liveliness lease:
# Fast DDS reports liveliness per writer count, not per robot), stops the team, re-measures the
# remaining robots' formation and re-plans. The failed robot's wheels: no agent stops them; its
# controllers' own watchdog (watchdog_timeout_s) does.
drill: robot_failure
description: one agent SIGKILLed mid-run; the planner detects it within the status lease, stops the team, re-plans with the remaining three and reaches the goal within 2 cm; the dead robot's watchdog stops its wheels
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 120
team_overrides:
  planner.on_robot_loss: replan
  # Detection = status age + up to one planner tick + delivery: within the lease.
  planner.robot_status_timeout_s: 0.7 * status_lease_s
sim_events:
  - {time_s: 10.0, type: robot_removed, robot: 2}
processes:
  - {time_s: 10.0, action: kill, process: haul-agent-2}
measure:
  detect: planner:recover
  safe: commanded_stop
  safe_robots: [1, 3, 4]
  recover: planner:running
criteria:
  outcome: goal
  max_distance_to_goal_m: 0.02
  collision_free: true
  max_detect_s: status_lease_s
  watchdog_stop: {robot: 2, max_s: watchdog_timeout_s + 0.3}
  no_crash: true
