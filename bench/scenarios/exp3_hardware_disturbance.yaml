# Experiment 3 of the paper (hardware): goal (3, 0), a 40 cm push of the payload at t = 30 s.
# The paper does not give the push direction; it is lateral (+y) here. Robot offsets are the
# measured hardware geometry of the authors' initial commit (R_i, theta_i), in the payload frame.
name: exp3_hardware_disturbance
start: [0.0, 0.0, 0.0]
goal: [3.0, 0.0, 0.0]
steps: 20
preset: paper-table
time_step_s: 8
formation:
  - {x_m: 0.31060, y_m: 0.36372}
  - {x_m: -0.26792, y_m: 0.39740}
  - {x_m: -0.26877, y_m: -0.36785}
  - {x_m: 0.27132, y_m: -0.39033}
robot: {wheel_radius_m: 0.033, wheel_separation_m: 0.287, max_wheel_speed_radps: 7.8}
disturbance: {time_s: 30.0, dx_m: 0.0, dy_m: 0.4}
