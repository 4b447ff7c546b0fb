# The demo's team (deploy/demo.sh): exp3_team.yaml's four robots and mission, with an obstacle
# in the payload's way at (1.5, 0): the straight line to the goal (3, 0) crosses its safety disc
# (system radius 0.5 m + margin 0.25 m), so the plan visibly goes around it; one more stands
# beside the corridor. Everything else as exp3_team.yaml (its comments say why).
team_name: exp3-demo

payload:
  mocap_body: payload

dds:
  domain_id: 0
  profiles_file: ../../deploy/dds/haul_profiles.xml
  participant_profile: haul_participant_loopback  # one host: unicast discovery on 127.0.0.1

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
    can: {interface: unixbus:haul-demo, left_node_id: 1, right_node_id: 2}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 2
    mocap_body: robot2
    formation: {x_m: -0.26792, y_m: 0.39740}
    can: {interface: unixbus:haul-demo, left_node_id: 3, right_node_id: 4}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 3
    mocap_body: robot3
    formation: {x_m: -0.26877, y_m: -0.36785}
    can: {interface: unixbus:haul-demo, left_node_id: 5, right_node_id: 6}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 4
    mocap_body: robot4
    formation: {x_m: 0.27132, y_m: -0.39033}
    can: {interface: unixbus:haul-demo, left_node_id: 7, right_node_id: 8}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287

planner:
  control_rate_hz: 50
  steps: 12
  step_time_s: 2.5
  preset: paper-table
  goal: [3.0, 0.0, 0.0]
  goal_tolerance_m: 0.02
  system_radius_m: 0.5
  safety_margin_m: 0.25
  mocap_timeout_s: 0.1
  formation_tolerance_m: 0.05
  robot_status_timeout_s: 0.3

obstacles:
  - {x_m: 1.5, y_m: -0.1, radius_m: 0.1}   # in the way: the payload goes around it (above)
  - {x_m: 2.4, y_m: -1.45, radius_m: 0.05}  # beside the corridor, below
