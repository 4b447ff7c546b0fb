# Experiment 2 of the paper in the plant simulator, in place of its Gazebo world
# (multiple-tb3-launcher's waffle_pi_multi.model; the team is exp2_team.yaml).
# How it matches that setting:
# - Poses: gazebo_ros_state published the true model states at 30 Hz, without noise or
#   delay; here mocap runs at 30 Hz with no noise, latency or lost frames.
# - Wheels: the TurtleBot3 diff-drive plugin runs at 30 Hz with max wheel acceleration 1.0.
#   That plugin ramps the wheels' rim speeds (m/s), so 1.0 is 1 m/s^2, i.e. 1.0 / 0.033 =
#   30.3 rad/s^2 at the wheel, here vel_ramp_rev_s2 = 30.3 / (2 pi) = 4.82 (gear ratio 1). Its
#   30 Hz update holds a command for up to 33 ms: a 20 ms first-order lag stands in for it.
# - Ground contact: ODE's wheel slip and bumps, which the paper does not quantify, stand as
#   0.05 rad/s of wheel-speed noise and 1 % slip.
# - Not modelled: the payload's revolute joints (the robots here move exactly as their wheels
#   say, so a formation error is the control's, not the joints' give).
# Run with: haul-launch --config sim/scenarios/exp2_team.yaml --scenario sim/scenarios/exp2_gazebo.yaml
#             --out DIR, or all methods: haul-bench closed-loop ... --paper exp2
description: Experiment 2 (the paper's Gazebo setting)
start: [0.0, 0.0, 0.0]
mocap:
  rate_hz: 30
  position_noise_m: 0.0
  yaw_noise_rad: 0.0
  latency_s: 0.0
  dropout_probability: 0.0
  up_axis: y
  natnet_version: '4.1'
motors:
  lag_s: 0.02
  wheel_speed_noise_radps: 0.05
  slip_fraction: 0.01
  vel_ramp_rev_s2: 4.82
  watchdog_timeout_s: 0.5
events: []
