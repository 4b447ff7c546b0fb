# A rogue DDS writer publishes commands for robot 2 that an agent must refuse: NaN twists,
# twists 10x out of range, and valid-looking twists that expired a second ago. It starts
# before the planner (so for ~3 s it alone speaks to robot 2: its wheels must not move at all)
# and goes on during the mission (which must complete, formation kept). The agent counts each
# kind.
drill: bad_commands
description: a rogue writer publishes NaN, out-of-range and expired commands for a robot; the agent rejects and counts them and never moves a wheel because of them
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 120
rogue: {robot: 2, time_s: 1.0, duration_s: 12.0, rate_hz: 30}
planner_start_s: 4.0
measure: {}
criteria:
  outcome: goal
  max_distance_to_goal_m: 0.02
  max_inter_robot_error_m: 0.02
  collision_free: true
  no_crash: true
  rogue: {min_counted_fraction: 0.9, wheels_still_before_planner: true}
