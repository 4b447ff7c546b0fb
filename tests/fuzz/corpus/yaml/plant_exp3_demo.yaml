# Experiment 3 in the plant simulator (the paper's hardware setting): the payload starts near
# the origin (the goal, (3, 0), is in the team config), four robots on the team config's
# formation, realistic OptiTrack noise (~1 mm, ~0.1 deg), 5 ms of Motive latency, a rare lost
# frame, motors with a 50 ms lag and a little wheel-speed noise.
# Run with: haul-sim --config sim/scenarios/exp3_team.yaml --scenario sim/scenarios/exp3_demo.yaml
#             --bus unixbus:haul-exp3 (keys: sim/scenarios/README.md)
description: Experiment 3 (hardware setting), no disturbance
start: [0.02, -0.01, 0.0]
mocap:
  rate_hz: 120
  position_noise_m: 0.001
  yaw_noise_rad: 0.002
  latency_s: 0.005
  dropout_probability: 0.002
  up_axis: y
  natnet_version: '4.1'
motors:
  lag_s: 0.05
  wheel_speed_noise_radps: 0.05
  slip_fraction: 0.0
  vel_ramp_rev_s2: 20
  watchdog_timeout_s: 0.5
events: []
