# Experiment 1 of the paper (pure simulation): 9 m straight initial path through five point
# obstacles, 4 robots. Robots sit at (+-0.3, +-0.3) so that the paper's 0.5 m system radius
# really covers them (the authors' 0.6 m offsets would stick out of their own bubble).
name: exp1_paper_sim
start: [-2.0, 0.0, 0.0]
goal: [7.0, 0.0, 0.0]
steps: 20
preset: paper-table
time_step_s: 8
system_radius_m: 0.5
safety_margin_m: 0.25
obstacles:
  - {x_m: 1.0, y_m: 0.4, radius_m: 0.0}
  - {x_m: 2.0, y_m: -0.4, radius_m: 0.0}
  - {x_m: 3.0, y_m: -0.6, radius_m: 0.0}
  - {x_m: 4.0, y_m: 0.7, radius_m: 0.0}
  - {x_m: 5.0, y_m: 0.4, radius_m: 0.0}
formation:
  - {x_m: 0.3, y_m: 0.3}
  - {x_m: -0.3, y_m: 0.3}
  - {x_m: -0.3, y_m: -0.3}
  - {x_m: 0.3, y_m: -0.3}
