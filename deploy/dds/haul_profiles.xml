<?xml version="1.0" encoding="UTF-8" ?>
<!--
  haul's Fast DDS profiles: the QoS of every topic, and how participants discover each other,
  in one place. Every haul process loads this file before it creates any entity
  (haul::dds::Participant does load_XML_profiles_file first), so nothing here is silently
  ignored. Profile names are referenced from code and team files; change values here, not names.

  Participants (the team file's dds.participant_profile picks one; deploy/README.md):
    haul_participant                  the default, for a LAN: simple discovery (multicast), UDPv4
                                      only (no shared memory: below). Participant lease 3 s,
                                      announced every 0.25 s: a robot that dies (power, kernel)
                                      is dropped within 3 s, a restarted process is heard again
                                      within 1 s.
    haul_participant_loopback         single-host runs (the simulated team, tests): UDPv4 on
                                      127.0.0.1 only, unicast discovery to the local participant
                                      ports, no multicast, no shared memory. With DDS Security it
                                      is also the one whose starts complete: with multicast
                                      discovery Fast DDS 2.9.1 left a pair unauthenticated in 9 of
                                      10 simultaneous starts of the eight participants, with
                                      unicast discovery in 0 of 20 (haul-secure-start, below).
    haul_participant_discovery_client large teams or networks that drop multicast: discovery
                                      through a Fast DDS Discovery Server (Debian's fastdds-tools:
                                      `fastdds discovery -i 0 -l ADDRESS -p 11811`, or
                                      deploy/systemd/haul-discovery-server.service); set its
                                      ADDRESS below. Data still flows directly between processes.
  Announcements every 0.25 s, not Fast DDS's 3 s or our former 1 s: a restarted participant
  (a planner, agent or bridge restarted by systemd) sometimes misses the first reply of a peer
  that has just discovered it. Fast DDS 2.9.1 drops a DATA(p) that reaches the new participant
  within a millisecond of its first announcement (seen with tshark: the peer's reply arrives,
  no ICMP, but the new participant never matches it), and the peer, which already knows the new
  participant, does not reply again. The new participant then learns of that peer only at the
  peer's next periodic announcement, so re-matching took up to one announcement period (0.8-1.2 s
  in 2 of 10 restarts at 1 s). At 0.25 s every restart is re-matched within ~0.5 s, also beside
  stress-ng (tests/dds_rematch_test.sh). The cost: one DATA(p) of ~0.5 kB per participant per
  0.25 s to the multicast group and to each known peer.

  No profile uses shared memory: Fast DDS's shared-memory transport works only between processes
  of one Unix user (its /dev/shm segments are private to their owner, and a reader that cannot
  open a writer's segment hears nothing, without an error), and a process that was SIGKILLed and
  restarted on the same host gets no more samples from the writers that outlived it.

  Topics (50 Hz control loop, 120 Hz mocap). Commands and statuses have one topic per robot,
  haul/robot/<id>/command and haul/robot/<id>/status, all with the profiles below:
    robot_command : best effort, latest only, deadline 100 ms, liveliness MANUAL_BY_TOPIC
                    lease 500 ms (every write asserts it). A lost command is replaced by the next
                    one 20 ms later; a resent stale one would be worse. AUTOMATIC liveliness is
                    avoided: Fast DDS 2.9 reports a dead AUTOMATIC writer late.
    robot_status  : best effort, latest only, deadline 200 ms, MANUAL_BY_TOPIC lease 300 ms:
                    the planner learns that an agent died within the lease.
    mocap_frame   : best effort, latest only, deadline 50 ms, MANUAL_BY_TOPIC lease 250 ms.
    plan_status   : best effort, latest only, no deadline (informational, every tick). Not
                    reliable: a reliable reader that outlived a killed planner did not hear the
                    restarted one for ~25 s (Fast DDS 2.9.1, tests/drills/planner_crash.yaml).
  A reader's deadline and lease must be >= its writer's, or the two do not match.

  ROS 2 topics (rt/<namespace>/cmd_vel, odom, <body>/pose) use ROS 2's own QoS, so that they
  match ROS 2 nodes on either middleware (README "ROS 2"); no deadline and AUTOMATIC liveliness,
  as ROS 2's defaults (staleness is judged on arrival age instead):
    ros2_command  : rmw_qos_profile_default: reliable, keep last 10, volatile. What
                    rclcpp's create_publisher(topic, 10) and `ros2 topic pub` use, and what base
                    drivers subscribe cmd_vel with; a reliable writer also matches a best-effort
                    reader.
    ros2_sensor   : rmw_qos_profile_sensor_data: best effort, keep last 5, volatile. For
                    Odometry and PoseStamped readers: best effort matches a writer of either
                    reliability, and the planner wants the newest sample, not a resent old one.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- UDPv4 only, no shared-memory transport: with Fast DDS 2.9.1's shared memory, a process
         that was SIGKILLed and restarted on the same host (an agent or the bridge as systemd
         restarts them) gets no more samples from the writers that outlived it; over UDP it is
         matched again and served (tests/drills/agent_crash_restart.yaml). -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>haul_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>haul_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <!-- Unicast discovery probes this many participant ports on 127.0.0.1 (4 by default;
             the simulated team has eight participants). -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="haul_participant">
      <rtps>
        <name>haul</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports><transport_id>haul_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="haul_participant_loopback">
      <rtps>
        <name>haul</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <!-- No multicast: discovery goes to the participant ports of 127.0.0.1. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <userTransports><transport_id>haul_udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="haul_participant_discovery_client">
      <rtps>
        <name>haul</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <!-- The GUID prefix of `fastdds discovery -i 0`; ADDRESS and port of the server. -->
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="robot_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="robot_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <data_writer profile_name="robot_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>300000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="robot_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>300000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <data_writer profile_name="mocap_frame_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="mocap_frame_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>250000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <data_writer profile_name="plan_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="plan_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- ROS 2 topics: ROS 2's QoS profiles (see the header). -->
    <data_writer profile_name="ros2_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="ros2_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_writer profile_name="ros2_sensor_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="ros2_sensor_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
