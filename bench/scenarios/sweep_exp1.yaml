# A tuning grid for `haul-bench sweep --grid bench/scenarios/sweep_exp1.yaml`: the paper's rule
# (distance to goal < 0.06 m, time <= 80 ms), here also requiring a collision-free path, over
# the factor graph's sigmas and the baselines' weights. 3^3 + 3^3 + 2 * 3^2 = 72 missions.
scenario: exp1_table1.yaml
criteria: {max_distance_to_goal_m: 0.06, max_time_ms: 80, require_collision_free: true}
rank_by: time
methods:
  fg:
    state_sigma: [0.1, 0.316, 1.0]
    obstacle_sigma: [0.03, 0.1, 0.3]
    tolerance: [0.001, 0.01, 0.1]
  mpc-c-g:
    w_state: [0.1, 1.0, 10.0]
    w_terminal: [100, 1000, 10000]
    tolerance: [0.00001, 0.0001, 0.001]
  mpc-p-g:
    w_motion: [0.01, 0.1, 1.0]
    w_obstacle: [0.3, 1.0, 3.0]
  mpc-p-gf:
    w_motion: [0.01, 0.1, 1.0]
    w_obstacle: [0.3, 1.0, 3.0]
