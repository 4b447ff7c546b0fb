# One motor controller goes silent (leaves the bus). An agent can only notice a missing
# heartbeat: with ODrive's default heartbeat (0.1 s) and the agent's default heartbeat_timeout_s
# (0.3 s) that takes 0.2-0.3 s, beyond 200 ms. So this drill configures the controllers'
# heartbeat at 50 Hz (ODrive's heartbeat_rate_ms is a setting) and the agents' timeout at 6
# periods: then the fault is reported and the team stopped within 200 ms.
drill: motor_fault_silent
description: one virtual ODrive axis goes silent; its agent reports the fault and the planner stops the team within 200 ms (50 Hz heartbeats)
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 60
team_overrides:
  robots[*].agent.heartbeat_timeout_s: 6 * heartbeat_period_s
scenario_overrides:
  motors.heartbeat_period_s: 0.02
sim_events:
  - {time_s: 8.0, type: controller_silent, robot: 3, side: left}
measure:
  detect: agent3:fault
  safe: commanded_stop
criteria:
  outcome: stopped
  max_detect_s: 0.2
  max_safe_s: 0.2
  collision_free: true
  no_crash: true
