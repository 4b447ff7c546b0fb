# The whole team through the real processes: haul-launch runs the Experiment 3 team on the
# userspace CAN bus and the report must show the goal within 2 cm, no collision, inter-robot
# error under 2 cm and no crash. It runs alone (RUN_SERIAL): a real-time run, and the other
# tests' load would starve it.
#
# Not registered: the same run on a real vcan0 inside user-mode Linux (team_run_test.sh vcan ...
# tests/e2e/exp3_team_uml.yaml tests/e2e/exp3_demo_uml.yaml), because it cannot pass on this
# machine. Measured 2026-12-14: a system call costs 114 us in the guest against 1.85 us on the
# host, and a thread wake-up far more; an idle Fast DDS participant takes 3.4 % of the guest's
# one CPU and an agent 9-14 % even at 10 Hz. The seven processes use 85-105 % of the guest at
# 10-20 Hz control (50 Hz: saturated), frames queue for seconds and the mission stops on late
# commands or silent controllers. It needs a kernel with vcan (then run_in_vcan.sh runs it
# directly or in a network namespace) or a faster user-mode Linux.
add_test(NAME e2e_team_run_userspace_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/team_run_test.sh userspace
          $<TARGET_FILE:haul_launch_cli> ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_team_run_userspace_test PROPERTIES
  TIMEOUT 300 RUN_SERIAL TRUE LABELS "integration;e2e")

# The same run with a mixed team (robots 3 and 4 on the ROS 2 cmd_vel path, their base drivers
# played by haul-ros2-base on Cyclone DDS) and haul-monitor watching it in tmux: the same
# criteria, and the monitor shows the plan, the payload and all four robots.
add_test(NAME e2e_team_run_ros2_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/team_run_ros2_test.sh
          $<TARGET_FILE:haul_launch_cli> $<TARGET_FILE:haul_monitor>
          ${CMAKE_CURRENT_SOURCE_DIR}/exp3_team_ros2.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_team_run_ros2_test PROPERTIES
  TIMEOUT 300 RUN_SERIAL TRUE LABELS "integration;e2e;ros2;monitor")

# The same mission without and with DDS Security (dds.security on, every process with its own
# identity), both checked as above; the end-to-end latency ratio is printed. Alone: real time.
add_test(NAME e2e_security_cost_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_cost_test.sh
          $<TARGET_FILE:haul_launch_cli> ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_security_cost_test PROPERTIES
  TIMEOUT 400 RUN_SERIAL TRUE LABELS "integration;e2e;security")
