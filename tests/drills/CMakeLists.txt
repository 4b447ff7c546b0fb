# Failure-injection drills (haul-drill, tests/drills/*.yaml): every drill, end to end through the
# real processes on the userspace CAN bus, in a private network namespace. Real time, one drill
# after the other (~6 min on the host): it runs alone (RUN_SERIAL), the other tests' load would
# starve it.
#
# Not registered: the drills on socketcan:vcan0 inside user-mode Linux (haul-drill --all --bus
# socketcan:vcan0 --team tests/e2e/exp3_team_uml.yaml --scenario tests/e2e/exp3_demo_uml.yaml
# through tests/vcan/run_in_vcan.sh): the team does not fit in the guest's one CPU yet
# (tests/e2e/CMakeLists.txt).
add_test(NAME drills_userspace_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_drills.sh $<TARGET_FILE:haul_drill_cli> --all)
set_tests_properties(drills_userspace_test PROPERTIES
  TIMEOUT 900 RUN_SERIAL TRUE LABELS "integration;drills")
