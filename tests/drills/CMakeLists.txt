# Failure-injection drills (haul-drill, tests/drills/*.yaml): every drill, end to end through the
# real processes on the userspace CAN bus, in a private network namespace. Real time, one drill
# after the other (~6 min on the host): no other real-time host run beside it (RESOURCE_LOCK
# host_realtime), though a light test or a QEMU guest may run beside it, as any load may.
add_test(NAME drills_userspace_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_drills.sh $<TARGET_FILE:haul_drill_cli> --all)
set_tests_properties(drills_userspace_test PROPERTIES
  TIMEOUT 900 RESOURCE_LOCK host_realtime LABELS "integration;drills")

# The drills that involve the CAN side, on a real vcan0 (tests/vcan/run_in_vcan.sh: the host's,
# else a QEMU guest's), with the same drill files and criteria; the flood must also show error
# frames, ENOBUFS and the can-raw filters at work (run_drills_vcan.sh). Reports are kept in the
# build tree. In QEMU (icount) the guest's time is virtual: host load stretches the wall time
# only, so it runs beside the host's tests (one guest at a time: RESOURCE_LOCK qemu_guest).
add_test(NAME drills_vcan_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_drills_vcan.sh $<TARGET_FILE:haul_drill_cli>
          ${CMAKE_CURRENT_BINARY_DIR}/vcan-reports agent_crash_restart bad_commands can_flood_drop
          motor_fault_error motor_fault_silent robot_failure)
set_tests_properties(drills_vcan_test PROPERTIES
  TIMEOUT 1800 RESOURCE_LOCK qemu_guest COST 1000
  ENVIRONMENT "${HAUL_VCAN_ENV};HAUL_VCAN_WAYS=host,netns,qemu"
  LABELS "integration;drills;vcan;qemu")
