# Experiment 3 with its disturbance: exp3_demo.yaml plus a 40 cm sideways (+y) push of the
# payload at t = 10 s, about 30 % into the ~30 s mission of exp3_team.yaml (the paper pushed at
# 30 s of its 160 s run; it does not give the direction).
description: Experiment 3 (hardware setting), 40 cm push at 30 % of the run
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
events:
  - {time_s: 10.0, type: push, dx_m: 0.0, dy_m: 0.4}
