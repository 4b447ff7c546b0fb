# Team config for Experiment 2 of the paper in the plant simulator (the paper ran it in Gazebo,
# after Koung et al.): four TurtleBot3 Waffle Pi at (+-1, +-1) under the payload, from the
# origin to (5, 3), no obstacles. Controllers on unixbus:haul-exp2 (played by haul-sim), mocap
# by unicast NatNet from 127.0.0.1. 20 steps of 2 s: a little under 0.15 m/s along the
# straight 5.83 m, well inside the TurtleBot's 0.26 m/s. How the plant matches the paper's
# Gazebo world is said in exp2_gazebo.yaml. Same schema as deploy/config/team.yaml.
team_name: exp2-sim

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
    formation: {x_m: 1.0, y_m: 1.0}
    can: {interface: unixbus:haul-exp2, left_node_id: 1, right_node_id: 2}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 2
    mocap_body: robot2
    formation: {x_m: -1.0, y_m: 1.0}
    can: {interface: unixbus:haul-exp2, left_node_id: 3, right_node_id: 4}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 3
    mocap_body: robot3
    formation: {x_m: -1.0, y_m: -1.0}
    can: {interface: unixbus:haul-exp2, left_node_id: 5, right_node_id: 6}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 4
    mocap_body: robot4
    formation: {x_m: 1.0, y_m: -1.0}
    can: {interface: unixbus:haul-exp2, left_node_id: 7, right_node_id: 8}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287

planner:
  control_rate_hz: 50
  steps: 20
  step_time_s: 2.0
  preset: paper-table
  goal: [5.0, 3.0, 0.0]
  goal_tolerance_m: 0.02
  system_radius_m: 0.5
  safety_margin_m: 0.25
  mocap_timeout_s: 0.1
  formation_tolerance_m: 0.05
  robot_status_timeout_s: 0.3


obstacles: []
