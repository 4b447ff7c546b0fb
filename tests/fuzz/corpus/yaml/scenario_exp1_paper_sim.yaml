# Experiment 1 of the paper (pure simulation): 9 m straight initial path through five point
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
  - {x: 1.0, y: 0.4, radius: 0.0}
  - {x: 2.0, y: -0.4, radius: 0.0}
  - {x: 3.0, y: -0.6, radius: 0.0}
  - {x: 4.0, y: 0.7, radius: 0.0}
  - {x: 5.0, y: 0.4, radius: 0.0}
formation:
  - {x: 0.3, y: 0.3}
  - {x: -0.3, y: 0.3}
  - {x: -0.3, y: -0.3}
  - {x: 0.3, y: -0.3}
