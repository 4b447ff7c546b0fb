# ROS 2 wire compatibility against a second DDS implementation: haul-planner (Fast DDS) and
# ROS 2 nodes played on Eclipse Cyclone DDS, compiled from the same ROS 2 message IDL.
add_executable(haul_cyclone_peer cyclone_peer.cc)
set_target_properties(haul_cyclone_peer PROPERTIES OUTPUT_NAME haul-cyclone-peer)
target_link_libraries(haul_cyclone_peer PRIVATE haul::ros2_cyclone haul_planner_team_world
                      haul::common)
haul_warnings(haul_cyclone_peer)

if(HAUL_BUILD_TESTS)
  # The planner drives two ROS 2 robots (Twist on rt/<ns>/cmd_vel, Odometry back) on poses
  # from PoseStamped topics, all from the Cyclone peer: goal reached; a robot's odometry stops:
  # the team is stopped with zero twists, naming the topic; idlc's own type names: no match.
  add_test(NAME ros2_cyclone_interop_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros2_interop_test.sh
            $<TARGET_FILE:haul_planner_main> $<TARGET_FILE:haul_cyclone_peer>
            ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(ros2_cyclone_interop_test PROPERTIES
    RESOURCE_LOCK host_realtime TIMEOUT 150 LABELS "integration;dds;ros2")
endif()
