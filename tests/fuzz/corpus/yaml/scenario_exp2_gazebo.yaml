# Experiment 2 of the paper (Gazebo world of Koung et al.): (0, 0) to (5, 3), four TurtleBot3
# Waffle Pi at (+-1, +-1), no obstacles.
name: exp2_gazebo
start: [0.0, 0.0, 0.0]
goal: [5.0, 3.0, 0.0]
steps: 20
preset: paper-table
time_step_s: 8
formation:
  - {x_m: 1.0, y_m: 1.0}
  - {x_m: -1.0, y_m: 1.0}
  - {x_m: -1.0, y_m: -1.0}
  - {x_m: 1.0, y_m: -1.0}
robot: {wheel_radius_m: 0.033, wheel_separation_m: 0.287, max_wheel_speed_radps: 7.8}
