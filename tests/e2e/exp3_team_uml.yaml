# Experiment 3 team for the hardware-in-the-loop run inside user-mode Linux: the same team as
# sim/scenarios/exp3_team.yaml, the same geometry and pass criteria, fitted to a guest whose
# one emulated CPU makes every system call ~60x dearer than the host's (measured 2026-12-14:
# 114 us against 1.85 us per read/write pair on this machine). At 50 Hz the seven processes
# need more than the whole CPU, so here the planner and the agents run at 20 Hz (mocap at
# 60 Hz in exp3_demo_uml.yaml), and the timeouts are widened for a guest that a loaded host
# starves for 100s of ms: controllers' heartbeat, the agents' start and idle waits, mocap and
# status timeouts, command expiry.
# Team config for the simulated Experiment 3 (the paper's hardware run): four robots under a
# payload at the measured hardware offsets (bench/scenarios/exp3_hardware_disturbance.yaml),
# the payload from near the origin to (3, 0), two obstacles beside the corridor. Everything runs
# on one host: the controllers on the userspace bus unixbus:haul-exp3 (played by haul-sim),
# mocap by unicast NatNet from haul-sim on 127.0.0.1. 12 steps of 2.5 s: the mission takes
# about 30 s. Same schema as deploy/config/team.yaml (documented there).
team_name: exp3-sim

payload:
  mocap_body: payload

dds:
  domain_id: 0
  profiles_file: haul_profiles_uml.xml

mocap:
  source: natnet:unicast:127.0.0.1
  up_axis: y
  server_address: 127.0.0.1
  local_address: 127.0.0.1
  command_port: 1510
  data_port: 1511
  natnet_version: auto
  stream_timeout_s: 0.5
  keepalive_interval_s: 1.0

robots:
  - id: 1
    mocap_body: robot1
    formation: {x_m: 0.31060, y_m: 0.36372}
    can: {interface: unixbus:haul-exp3, left_node_id: 1, right_node_id: 2}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
    agent: {control_rate_hz: 20, heartbeat_timeout_s: 2.0, start_timeout_s: 20.0, idle_timeout_s: 60.0}
  - id: 2
    mocap_body: robot2
    formation: {x_m: -0.26792, y_m: 0.39740}
    can: {interface: unixbus:haul-exp3, left_node_id: 3, right_node_id: 4}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
    agent: {control_rate_hz: 20, heartbeat_timeout_s: 2.0, start_timeout_s: 20.0, idle_timeout_s: 60.0}
  - id: 3
    mocap_body: robot3
    formation: {x_m: -0.26877, y_m: -0.36785}
    can: {interface: unixbus:haul-exp3, left_node_id: 5, right_node_id: 6}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
    agent: {control_rate_hz: 20, heartbeat_timeout_s: 2.0, start_timeout_s: 20.0, idle_timeout_s: 60.0}
  - id: 4
    mocap_body: robot4
    formation: {x_m: 0.27132, y_m: -0.39033}
    can: {interface: unixbus:haul-exp3, left_node_id: 7, right_node_id: 8}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
    agent: {control_rate_hz: 20, heartbeat_timeout_s: 2.0, start_timeout_s: 20.0, idle_timeout_s: 60.0}

planner:
  control_rate_hz: 20
  steps: 12
  step_time_s: 2.5
  preset: paper-table
  goal: [3.0, 0.0, 0.0]
  goal_tolerance_m: 0.02
  system_radius_m: 0.5
  safety_margin_m: 0.25
  mocap_timeout_s: 0.5
  start_timeout_s: 40.0
  command_expiry_s: 0.5
  formation_tolerance_m: 0.05
  robot_status_timeout_s: 1.5

obstacles:
  - {x_m: 1.5, y_m: 1.35, radius_m: 0.05}
  - {x_m: 2.2, y_m: -1.35, radius_m: 0.05}
