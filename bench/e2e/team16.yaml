# 16 robots under one payload for the end-to-end latency benchmark (bench/e2e/latency.sh):
# sim/scenarios/exp3_team.yaml (goal (3, 0), the same obstacles and planner) with the team on a
# 4 x 4 grid 0.3 m apart, so the system radius grows to 0.8 m. Runs with
# bench/e2e/demo16.yaml. The agents allow 1 s of controller silence (0.3 s in exp3_team.yaml): 16
# agents starting at once on one shared userspace bus delay heartbeats past 0.3 s.
team_name: exp3-16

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
    formation: {x_m: 0.45, y_m: 0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 0, right_node_id: 1}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 2
    mocap_body: robot2
    formation: {x_m: 0.15, y_m: 0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 2, right_node_id: 3}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 3
    mocap_body: robot3
    formation: {x_m: -0.15, y_m: 0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 4, right_node_id: 5}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 4
    mocap_body: robot4
    formation: {x_m: -0.45, y_m: 0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 6, right_node_id: 7}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 5
    mocap_body: robot5
    formation: {x_m: 0.45, y_m: 0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 8, right_node_id: 9}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 6
    mocap_body: robot6
    formation: {x_m: 0.15, y_m: 0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 10, right_node_id: 11}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 7
    mocap_body: robot7
    formation: {x_m: -0.15, y_m: 0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 12, right_node_id: 13}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 8
    mocap_body: robot8
    formation: {x_m: -0.45, y_m: 0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 14, right_node_id: 15}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 9
    mocap_body: robot9
    formation: {x_m: 0.45, y_m: -0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 16, right_node_id: 17}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 10
    mocap_body: robot10
    formation: {x_m: 0.15, y_m: -0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 18, right_node_id: 19}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 11
    mocap_body: robot11
    formation: {x_m: -0.15, y_m: -0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 20, right_node_id: 21}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 12
    mocap_body: robot12
    formation: {x_m: -0.45, y_m: -0.15}
    can: {interface: unixbus:haul-e2e16, left_node_id: 22, right_node_id: 23}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 13
    mocap_body: robot13
    formation: {x_m: 0.45, y_m: -0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 24, right_node_id: 25}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 14
    mocap_body: robot14
    formation: {x_m: 0.15, y_m: -0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 26, right_node_id: 27}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 15
    mocap_body: robot15
    formation: {x_m: -0.15, y_m: -0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 28, right_node_id: 29}
    agent: {heartbeat_timeout_s: 1.0}
  - id: 16
    mocap_body: robot16
    formation: {x_m: -0.45, y_m: -0.45}
    can: {interface: unixbus:haul-e2e16, left_node_id: 30, right_node_id: 31}
    agent: {heartbeat_timeout_s: 1.0}

planner:
  control_rate_hz: 50
  steps: 12
  step_time_s: 2.5
  preset: paper-table
  goal: [3.0, 0.0, 0.0]
  goal_tolerance_m: 0.02
  system_radius_m: 0.8
  safety_margin_m: 0.25
  mocap_timeout_s: 0.1
  formation_tolerance_m: 0.05
  robot_status_timeout_s: 0.3

obstacles:
  - {x_m: 1.5, y_m: 1.35, radius_m: 0.05}
  - {x_m: 2.2, y_m: -1.35, radius_m: 0.05}
