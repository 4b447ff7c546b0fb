# sim/scenarios/exp3_demo.yaml for the 16-robot latency run (bench/e2e/team16.yaml): encoder
# estimates at 20 Hz instead of 100 Hz. All 32 controllers share one userspace bus here, which
# copies every frame to every node (17 of them), where each real robot has a CAN bus of its own.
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
  encoder_period_s: 0.05
  watchdog_timeout_s: 0.5
events: []
