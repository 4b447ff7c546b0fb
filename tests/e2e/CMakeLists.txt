# The whole team through the real processes: haul-launch runs the Experiment 3 team on the
# userspace CAN bus and the report must show the goal within 2 cm, no collision, inter-robot
# error under 2 cm and no crash. It runs alone (RUN_SERIAL): a real-time run, and the other
# tests' load would starve it.
#
# Not registered yet: the same run on a real vcan0 inside user-mode Linux
# (team_run_test.sh vcan ... tests/e2e/exp3_team_uml.yaml tests/e2e/exp3_demo_uml.yaml). In
# the guest's one emulated CPU the seven processes fall seconds behind (end-to-end latency
# about 7 s measured on 2026-12-14), so the mission cannot pass there yet.
add_test(NAME e2e_team_run_userspace_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/team_run_test.sh userspace
          $<TARGET_FILE:haul_launch_cli> ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_team_run_userspace_test PROPERTIES
  TIMEOUT 300 RUN_SERIAL TRUE LABELS "integration;e2e")

# The same mission without and with DDS Security (dds.security on, every process with its own
# identity), both checked as above; the end-to-end latency ratio is printed. Alone: real time.
add_test(NAME e2e_security_cost_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_cost_test.sh
          $<TARGET_FILE:haul_launch_cli> ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml
          ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_demo.yaml)
set_tests_properties(e2e_security_cost_test PROPERTIES
  TIMEOUT 400 RUN_SERIAL TRUE LABELS "integration;e2e;security")
