# No mocap frame for 0.5 s. The planner's deadline is the age of its last frame
# (mocap_timeout_s): so the times count from the last frame that arrived before the silence.
# "Every wheel commanded to zero" is the planner's STOP to every robot (zero twist, both wheels
# zero): within the deadline plus one tick. The agents then ramp the wheels down within their
# acceleration limit (the report shows the setpoints and the wheels too). When frames return the
# plan goes on from where it stopped.
drill: mocap_dropout
description: no mocap frames for 0.5 s; every wheel is commanded to zero within the mocap deadline plus one tick; the mission resumes when frames return and completes
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 120
sim_events:
  - {time_s: 12.0, type: mocap_dropout, duration_s: 0.5}
measure:
  from: last_mocap_frame
  detect: planner:hold
  safe: commanded_stop
  recover: planner:running
criteria:
  outcome: goal
  max_distance_to_goal_m: 0.02
  max_detect_s: mocap_timeout_s + planner_tick_s
  max_safe_s: mocap_timeout_s + planner_tick_s
  # Frames return 0.5 s after the last one: resumed within a few ticks of that.
  max_recover_s: 0.5 + 3 * planner_tick_s
  collision_free: true
  no_crash: true
