<?xml version="1.0" encoding="UTF-8" ?>
<!--
  GENERATED VARIANT for user-mode Linux runs (tests/e2e): deploy/dds/haul_profiles.xml with
  every deadline and liveliness lease six times longer, because one emulated CPU shared by
  seven processes is starved for 100s of ms. Regenerate it when the original changes.

  haul's Fast DDS QoS profiles. Every haul process loads this file before it creates any
  entity (haul::dds::Participant does load_XML_profiles_file first), so nothing here is
  silently ignored. Profile names are referenced from code; change values here, not names.

  Timing contract (50 Hz control loop, 120 Hz mocap):
    robot_command : best effort, latest per robot, deadline 100 ms, liveliness MANUAL_BY_TOPIC
                    lease 500 ms (every write asserts it). A lost command is replaced by the next
                    one 20 ms later; a resent stale one would be worse. AUTOMATIC liveliness is
                    avoided: Fast DDS 2.9 reports a dead AUTOMATIC writer late.
    robot_status  : best effort, latest per robot, deadline 200 ms, MANUAL_BY_TOPIC lease 300 ms:
                    the planner learns that an agent died within the lease.
    mocap_frame   : best effort, latest only, deadline 50 ms, MANUAL_BY_TOPIC lease 250 ms.
    plan_status   : reliable, latest only, no deadline (informational).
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
    </transport_descriptors>
    <participant profile_name="haul_participant">
      <rtps>
        <name>haul</name>
        <userTransports><transport_id>haul_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <data_writer profile_name="robot_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- One instance per robot; Fast DDS's default of 10 would cap the team at 10. -->
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>600000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="robot_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- One instance per robot; Fast DDS's default of 10 would cap the team at 10. -->
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>600000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <data_writer profile_name="robot_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- One instance per robot; Fast DDS's default of 10 would cap the team at 10. -->
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>800000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="robot_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- One instance per robot; Fast DDS's default of 10 would cap the team at 10. -->
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>800000000</nanosec></lease_duration>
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
        <deadline><period><sec>0</sec><nanosec>300000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>500000000</nanosec></lease_duration>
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
        <deadline><period><sec>0</sec><nanosec>300000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>500000000</nanosec></lease_duration>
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
