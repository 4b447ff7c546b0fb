# The whole team through the real processes: haul-launch runs the Experiment 3 team on the
# userspace CAN bus and the report must show the goal within 2 cm, no collision, inter-robot
# error under 2 cm and no crash. No other real-time host run beside it (RESOURCE_LOCK
# host_realtime).
add_test(NAME e2e_team_run_userspace_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/team_run_test.sh userspace
          $<TARGET_FILE:haul_launch_cli> ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_team_run_userspace_test PROPERTIES
  TIMEOUT 300 RESOURCE_LOCK host_realtime LABELS "integration;e2e")

# The same run with a mixed team (robots 3 and 4 on the ROS 2 cmd_vel path, their base drivers
# played by haul-ros2-base on Cyclone DDS) and haul-monitor watching it in tmux: the same
# criteria, and the monitor shows the plan, the payload and all four robots.
add_test(NAME e2e_team_run_ros2_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/team_run_ros2_test.sh
          $<TARGET_FILE:haul_launch_cli> $<TARGET_FILE:haul_monitor>
          ${CMAKE_CURRENT_SOURCE_DIR}/exp3_team_ros2.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_team_run_ros2_test PROPERTIES
  TIMEOUT 300 RESOURCE_LOCK host_realtime LABELS "integration;e2e;ros2;monitor")

# The same mission without and with DDS Security (dds.security on, every process with its own
# identity), both checked as above; the end-to-end latency ratio is printed. Alone: real time.
add_test(NAME e2e_security_cost_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_cost_test.sh
          $<TARGET_FILE:haul_launch_cli> ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_security_cost_test PROPERTIES
  TIMEOUT 400 RESOURCE_LOCK host_realtime LABELS "integration;e2e;security")

# Hardware in the loop: the same team and scenario with every agent and haul-sim on a real
# vcan0 (the kernel's SocketCAN, can-raw), through haul-launch, where run_in_vcan.sh finds one:
# the host's, else a QEMU guest's (icount: the guest's clock is virtual, so its timing figures
# are guest figures and host load stretches only the wall time). The same criteria; the report
# (metrics.json, paths.svg, logs/, where.json) is kept in the build tree. User-mode Linux cannot
# carry the team (a system call costs 60x the host's; measured 2026-12-14).
add_test(NAME e2e_team_run_vcan_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/team_run_test.sh vcan
          $<TARGET_FILE:haul_launch_cli> ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml ${CMAKE_CURRENT_BINARY_DIR}/hil-report)
set_tests_properties(e2e_team_run_vcan_test PROPERTIES
  TIMEOUT 900 RESOURCE_LOCK qemu_guest COST 900
  ENVIRONMENT "${HAUL_VCAN_ENV};HAUL_VCAN_WAYS=host,netns,qemu" LABELS "integration;e2e;vcan;qemu")
