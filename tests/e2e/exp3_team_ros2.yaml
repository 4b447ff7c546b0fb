# sim/scenarios/exp3_team.yaml with a mixed team: robots 1 and 2 on haul-agent, robots 3 and 4
# on the ROS 2 path (interface ros2): the planner streams geometry_msgs/Twist to
# rt/tb3_3/cmd_vel and rt/tb3_4/cmd_vel and reads their nav_msgs/Odometry, and haul-launch
# starts haul-ros2-base (their simulated ROS 2 base drivers, on Cyclone DDS) in place of their
# agents. Their can sections tell haul-sim and haul-ros2-base where their motors are.
team_name: exp3-mixed

payload:
  mocap_body: payload

dds:
  domain_id: 0
  profiles_file: ../../deploy/dds/haul_profiles.xml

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
  - id: 2
    mocap_body: robot2
    formation: {x_m: -0.26792, y_m: 0.39740}
    can: {interface: unixbus:haul-exp3, left_node_id: 3, right_node_id: 4}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 3
    mocap_body: robot3
    formation: {x_m: -0.26877, y_m: -0.36785}
    interface: ros2
    ros_namespace: tb3_3
    can: {interface: unixbus:haul-exp3, left_node_id: 5, right_node_id: 6}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 4
    mocap_body: robot4
    formation: {x_m: 0.27132, y_m: -0.39033}
    interface: ros2
    ros_namespace: tb3_4
    can: {interface: unixbus:haul-exp3, left_node_id: 7, right_node_id: 8}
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
  - {x_m: 1.5, y_m: 1.35, radius_m: 0.05}
  - {x_m: 2.2, y_m: -1.35, radius_m: 0.05}
