# Experiment 1 with the authors' code defaults (reference-code preset: near-hard terminal
# anchor, tolerance 0.1) instead of Table II. Otherwise identical to exp1_paper_sim.yaml.
name: exp1_reference_code
start: [-2.0, 0.0, 0.0]
goal: [7.0, 0.0, 0.0]
steps: 20
preset: reference-code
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
