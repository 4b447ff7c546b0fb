# Cross-process tests of haul-sim (issue 7): the simulator on a real (userspace) CAN bus and
# real UDP, with a small agent stand-in on the bus and the real haul-mocap-bridge decoding its
# NatNet stream.
# Real-time runs (whole missions) take RESOURCE_LOCK host_realtime: two of them beside each
# other on two cores starve, and a starved run fails for the wrong reason.

add_executable(haul_sim_peer sim_peer.cc)
set_target_properties(haul_sim_peer PROPERTIES OUTPUT_NAME haul-sim-peer)
target_link_libraries(haul_sim_peer PRIVATE haul::can haul::common)
haul_warnings(haul_sim_peer)

if(HAUL_BUILD_TESTS)
  add_test(NAME sim_process_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_process_test.sh
            $<TARGET_FILE:haul_sim_main> $<TARGET_FILE:haul_mocap_bridge_main>
            $<TARGET_FILE:haul_sim_peer>)
  set_tests_properties(sim_process_test PROPERTIES TIMEOUT 60 LABELS "integration;sim;mocap")
  # The same on SocketCAN (vcan0): the host's, one in a network namespace, a QEMU guest's or
  # user-mode Linux's (tests/vcan/README.md).
  add_test(NAME sim_vcan_test
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/vcan/run_in_vcan.sh
            bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_process_test.sh
            $<TARGET_FILE:haul_sim_main> $<TARGET_FILE:haul_mocap_bridge_main>
            $<TARGET_FILE:haul_sim_peer> socketcan:vcan0)
  set_tests_properties(sim_vcan_test PROPERTIES RESOURCE_LOCK qemu_guest TIMEOUT 150
    ENVIRONMENT "${HAUL_VCAN_ENV}" LABELS "integration;sim;vcan")
  # The whole stack (bridge, four agents, planner) on the simulator, for both Experiment 3
  # scenarios: ~35 s each, and three cores' worth of processes.
  foreach(scenario exp3_demo exp3_disturbance)
    add_test(NAME sim_mission_test_${scenario}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_mission_test.sh ${PROJECT_BINARY_DIR}
              ${PROJECT_SOURCE_DIR} ${scenario})
    set_tests_properties(sim_mission_test_${scenario} PROPERTIES RESOURCE_LOCK host_realtime TIMEOUT 150
      LABELS "integration;sim;mission;dds")
  endforeach()
endif()
