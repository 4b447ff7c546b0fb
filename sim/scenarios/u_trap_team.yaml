# Team config for a hard scene in the plant simulator: u-trap/r4/s1000 of `haul-bench scenes`
# (bench/src/scenes.h), a U of discs open toward the start in front of the goal. Four robots on
# the scene's ring, from the origin to (7, 0); the obstacles are the scene's, copied here.
# Controllers on unixbus:haul-utrap. 20 steps of 2.5 s. Run with the exp3_demo.yaml plant
# (realistic OptiTrack noise, 50 ms motor lag): haul-bench closed-loop --config this
# --scenario sim/scenarios/exp3_demo.yaml --out DIR. Same schema as deploy/config/team.yaml.
team_name: u-trap-sim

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
    formation: {x_m: 0.2828, y_m: 0.2828}
    can: {interface: unixbus:haul-utrap, left_node_id: 1, right_node_id: 2}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 2
    mocap_body: robot2
    formation: {x_m: -0.2828, y_m: 0.2828}
    can: {interface: unixbus:haul-utrap, left_node_id: 3, right_node_id: 4}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 3
    mocap_body: robot3
    formation: {x_m: -0.2828, y_m: -0.2828}
    can: {interface: unixbus:haul-utrap, left_node_id: 5, right_node_id: 6}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 4
    mocap_body: robot4
    formation: {x_m: 0.2828, y_m: -0.2828}
    can: {interface: unixbus:haul-utrap, left_node_id: 7, right_node_id: 8}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287

planner:
  control_rate_hz: 50
  steps: 20
  step_time_s: 2.5
  preset: paper-table
  goal: [7.0, 0.0, 0.0]
  goal_tolerance_m: 0.02
  system_radius_m: 0.52  # the ring (0.4 m) plus a robot (0.12 m), as the scene's bubble
  safety_margin_m: 0.25
  mocap_timeout_s: 0.1
  formation_tolerance_m: 0.05
  robot_status_timeout_s: 0.3


obstacles:
  - {x_m: 4.6986, y_m: -0.8502, radius_m: 0.2000}
  - {x_m: 4.6986, y_m: -0.5096, radius_m: 0.2000}
  - {x_m: 4.6986, y_m: -0.1691, radius_m: 0.2000}
  - {x_m: 4.6986, y_m: 0.1714, radius_m: 0.2000}
  - {x_m: 4.6986, y_m: 0.5119, radius_m: 0.2000}
  - {x_m: 4.6986, y_m: 0.8524, radius_m: 0.2000}
  - {x_m: 4.6986, y_m: 1.1929, radius_m: 0.2000}
  - {x_m: 4.6986, y_m: 1.5335, radius_m: 0.2000}
  - {x_m: 2.9326, y_m: -0.8502, radius_m: 0.2000}
  - {x_m: 3.2991, y_m: -0.8502, radius_m: 0.2000}
  - {x_m: 3.6656, y_m: -0.8502, radius_m: 0.2000}
  - {x_m: 4.0321, y_m: -0.8502, radius_m: 0.2000}
  - {x_m: 4.3986, y_m: -0.8502, radius_m: 0.2000}
  - {x_m: 2.9326, y_m: 1.5335, radius_m: 0.2000}
  - {x_m: 3.2991, y_m: 1.5335, radius_m: 0.2000}
  - {x_m: 3.6656, y_m: 1.5335, radius_m: 0.2000}
  - {x_m: 4.0321, y_m: 1.5335, radius_m: 0.2000}
  - {x_m: 4.3986, y_m: 1.5335, radius_m: 0.2000}
