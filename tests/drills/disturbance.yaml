# The paper's hardware test: the payload is pushed 40 cm sideways about 30 % into the run
# (exp3_team's mission takes ~30 s; the push at 10 s). The team re-plans from the measured pose
# every tick, so it recovers on its own: nothing to detect, nothing to stop.
drill: disturbance
description: payload pushed 40 cm sideways 30 % into the run; the team recovers and reaches the goal within 1 cm of the ground truth, no collision
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 120
team_overrides:
  # The planner stops on its own (mocap) measurement; 1 cm on the truth needs a tighter stop
  # than exp3_team's 2 cm.
  planner.goal_tolerance_m: 0.008
sim_events:
  - {time_s: 10.0, type: push, dx_m: 0.0, dy_m: 0.4}
measure: {}
criteria:
  outcome: goal
  max_distance_to_goal_m: 0.01
  collision_free: true
  max_inter_robot_error_m: 0.02
  no_crash: true
