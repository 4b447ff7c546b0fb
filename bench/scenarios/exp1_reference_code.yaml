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
