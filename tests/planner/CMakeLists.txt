# haul-planner across processes: the real planner against haul-fake-team over DDS.
add_executable(haul_fake_team fake_team.cc)
set_target_properties(haul_fake_team PROPERTIES OUTPUT_NAME haul-fake-team)
target_link_libraries(haul_fake_team PRIVATE haul_planner_team_world haul::idl haul::common)
haul_warnings(haul_fake_team)

if(HAUL_BUILD_TESTS)
  # Goal reached (exit 0), a robot with no agent (named, team stopped), a mocap stall (STOP
  # held, mission resumes), each bounded; inside a private network namespace when possible.
  add_test(NAME planner_mission_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/planner_mission_test.sh
            $<TARGET_FILE:haul_planner_main> $<TARGET_FILE:haul_fake_team>
            ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(planner_mission_test PROPERTIES RESOURCE_LOCK host_realtime TIMEOUT 200 LABELS "integration;dds")
endif()

if(HAUL_BUILD_TESTS)
  # Prints haul-planner's tick and solve median/p99 and CPU at 50 Hz with 4 and 16 robots (5 s
  # each; run tests/planner/planner_bench.sh by hand for longer runs).
  add_test(NAME planner_bench
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/planner_bench.sh
            $<TARGET_FILE:haul_planner_main> $<TARGET_FILE:haul_fake_team>
            ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml 5 4 16)
  set_tests_properties(planner_bench PROPERTIES TIMEOUT 90 LABELS "bench;dds")
endif()

if(HAUL_BUILD_TESTS)
  # haul-monitor in tmux during a short real mission: the screen shows the plan, the payload
  # and every robot, it changes as the team drives, and q quits it cleanly.
  add_test(NAME monitor_tmux_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/monitor_tmux_test.sh
            $<TARGET_FILE:haul_planner_main> $<TARGET_FILE:haul_fake_team>
            $<TARGET_FILE:haul_monitor> ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(monitor_tmux_test PROPERTIES RESOURCE_LOCK host_realtime TIMEOUT 90
                       LABELS "integration;dds;monitor")
endif()

if(HAUL_BUILD_TESTS)
  # haul-monitor with DDS Security on, as the monitor role: it sees a secured planner and agent;
  # without the team's certificate it sees nothing.
  add_test(NAME monitor_secure_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/monitor_secure_test.sh
            $<TARGET_FILE:haul_planner_main> $<TARGET_FILE:haul_agent>
            $<TARGET_FILE:haul_odrive_peer> $<TARGET_FILE:haul_monitor>
            ${PROJECT_SOURCE_DIR}/deploy/security/haul-security
            ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(monitor_secure_test PROPERTIES RESOURCE_LOCK host_realtime TIMEOUT 90
                       LABELS "integration;dds;monitor;security")
endif()
