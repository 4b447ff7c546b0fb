# haul team configuration: read by haul-planner, every haul-agent, haul-mocap-bridge and haul-sim.
# One schema for all of them (every key, bound and default: deploy/config/README.md). Every key is checked on
# load: an unknown key, a wrong type, a NaN or an out-of-range value stops the process with
# "<file>: <key path>: <what>, got <value>". Units are in the key names.
#
# This file describes the four-robot square team of the paper's Gazebo experiment (robots at
# (+-1, +-1) m under a payload), as the simulator runs it on vcan0.

team_name: square4

payload:
  mocap_body: payload          # rigid-body name of the payload in the mocap stream

dds:
  domain_id: 0                 # 0..232; every process of one team uses the same domain
  profiles_file: ../dds/haul_profiles.xml   # QoS profiles; relative to this file
  participant_profile: haul_participant     # in profiles_file: haul_participant (LAN),
                               #   haul_participant_loopback (one host), or
                               #   haul_participant_discovery_client (via a Discovery Server)
  security:                    # DDS Security for every process (deploy/security/README.md)
    enabled: false             # true: authenticated, encrypted, access-controlled DDS
    dir: ../security           # relative to this file: haul-security team makes it; each
                               #   process uses its role's identity in it (planner/, bridge/,
                               #   monitor/, agent-<id>/)
    restart_stuck_handshake_s: 4.0  # 0 (off) or 1..60: a handshake unfinished this long makes
                               #   the participant start afresh (Fast DDS 2.9.1 leaves some)

mocap:                          # haul-mocap-bridge: how to reach OptiTrack Motive (NatNet)
  source: natnet:multicast      # default --source: natnet:multicast | natnet:unicast[:HOST] |
                                #   pcap:FILE | csv:FILE (see mocap_bridge/README.md)
  up_axis: y                    # the axis Motive streams as up: y (Motive's default) or z
  server_address: 127.0.0.1     # Motive's IPv4 address: commands, and unicast when no HOST
  local_address: 0.0.0.0        # IPv4 interface to listen on and join the group on
  multicast_group: 239.255.42.99  # Motive > Streaming > Multicast Interface
  command_port: 1510            # Motive's command port
  data_port: 1511               # Motive's data port (multicast, and our unicast listening port)
  natnet_version: auto          # auto: learnt from SERVERINFO; 3.1, 4.1, ...: for captures
                                #   that hold no SERVERINFO packet
  stream_timeout_s: 0.5         # no frame for this long: warn, and (unicast) connect again
  keepalive_interval_s: 1.0     # unicast: keep-alive to Motive this often
  input: bridge                 # where haul-planner's poses come from: bridge (MocapFrame from
                                #   haul-mocap-bridge) | ros2 (a ROS 2 mocap driver's
                                #   geometry_msgs/PoseStamped, one topic per body:
                                #   rt/<ros_namespace>/<mocap_body>/pose; README "ROS 2")
  # ros_namespace: vrpn         # input ros2: the mocap driver's namespace; empty: rt/<body>/pose

robots:                         # one entry per robot; ids unique, >= 1
  - id: 1
    mocap_body: robot1          # rigid-body name of this robot in the mocap stream
    formation: {x_m: 1.0, y_m: 1.0}   # offset from the payload centroid in the payload frame,
                                      # or `auto` to measure it from mocap at start
    can:
      interface: vcan0          # CAN bus: SocketCAN interface (can0 on hardware, vcan0 in
                                # tests; also socketcan:IFACE) or unixbus:NAME, the userspace
                                # bus for hosts without kernel CAN (robot_agent/README.md)
      left_node_id: 1           # motor-controller node ids, 0..63, unique per interface
      right_node_id: 2
      protocol: odrive_cansimple  # motor-controller protocol (only odrive_cansimple so far)
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287   # distance between the wheel contact points
    gear_ratio: 1.0             # motor turns per wheel turn
    left_direction: 1           # +1/-1: motor sign for wheel-forward (mirrored motors: -1)
    right_direction: -1
    max_wheel_speed_radps: 8.0  # wheel speed limit; commands are saturated keeping v/w
    max_linear_mps: 0.26
    max_angular_radps: 1.82
    cmd_timeout_s: 0.25         # agent stops the motors this long after the last fresh command
    interface: haul             # haul: driven by haul-agent (RobotCommand/RobotStatus) | ros2:
                                #   the robot runs its own ROS 2 base driver; the planner streams
                                #   geometry_msgs/Twist to rt/<ros_namespace>/cmd_vel and reads
                                #   nav_msgs/Odometry from rt/<ros_namespace>/odom (its liveness);
                                #   can and agent then only matter to haul-sim (README "ROS 2")
    ros_namespace: tb3_1        # the robot's ROS 2 namespace; required for interface ros2
    agent:                      # haul-agent's loop and watchdog; every key optional (defaults)
      control_rate_hz: 50       # 10..1000; Set_Input_Vel stream and RobotStatus rate
      max_wheel_accel_radps2: 40.0  # wheel acceleration limit while following commands
      stop_ramp_s: 0.25         # 0..2; stale command: both wheels ramp to zero within this
      idle_timeout_s: 5.0       # > cmd_timeout_s + stop_ramp_s; no command this long: axes IDLE
      heartbeat_timeout_s: 0.3  # 2 periods..2 s; a controller silent this long is a fault
      start_timeout_s: 3.0      # <= 60; bounded wait for CLOSED_LOOP_CONTROL at start
      realtime_priority: 0      # 0: normal; 1..99: control loop and CAN reader at SCHED_FIFO
                                #   (needs the unit's LimitRTPRIO=, or root; else a warning)
      lock_memory: false        # mlockall (needs LimitMEMLOCK=infinity, or root; else a warning)
  - id: 2
    mocap_body: robot2
    formation: {x_m: -1.0, y_m: 1.0}
    can: {interface: vcan0, left_node_id: 3, right_node_id: 4}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 3
    mocap_body: robot3
    formation: {x_m: -1.0, y_m: -1.0}
    can: {interface: vcan0, left_node_id: 5, right_node_id: 6}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
  - id: 4
    mocap_body: robot4
    formation: {x_m: 1.0, y_m: -1.0}
    can: {interface: vcan0, left_node_id: 7, right_node_id: 8}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287

planner:
  control_rate_hz: 50          # receding-horizon ticks per second
  steps: 20                    # N waypoints from start to goal
  step_time_s: 8.0             # Ts of the centroid motion model (paper: 8 s)
  preset: paper-table          # noise preset: paper-table | reference-code
  goal: [5.0, 3.0, 0.0]        # payload-centroid goal [x_m, y_m, yaw_rad] in the world frame
  goal_tolerance_m: 0.01       # mission ends when the centroid is this close to the goal
  system_radius_m: 0.5         # disk covering the payload and the robots
  safety_margin_m: 0.25        # added to system_radius_m: the safety bubble R
  mocap_timeout_s: 0.1         # no fresh mocap for this long: stop the team
  formation_tolerance_m: 0.05  # measured vs configured formation at start
  robot_status_timeout_s: 0.3  # no status from a robot for this long: stop the team
  start_timeout_s: 10.0        # haul-planner waits this long for every mocap body and agent
  on_robot_loss: stop          # robot lost (liveliness, status timeout, fault bit): stop the
                               #   team and exit 3 | replan: drop it, re-measure, continue |
                               #   wait: stop the team until it is back (its agent restarted),
                               #   at most start_timeout_s, re-measure, continue (else exit 3)
  heading_tolerance_rad: 0.05  # robots pivot until this close to the travel heading
  heading_gain: 2.0            # 1/s: heading-correction yaw rate per rad of error (driving)
  along_track_gain: 0.5        # 1/s: extra speed per m behind the plan (driving)
  command_expiry_s: 0.1        # >= one control period; agents drop older commands
  goal_hold_s: 0.5             # STOP this long at the goal, then exit 0

obstacles:                     # circles in the world frame; radius 0 is a point obstacle
  - {x_m: 2.5, y_m: 1.9, radius_m: 0.0}
