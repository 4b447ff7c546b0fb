# Cross-process and vcan tests of robot_agent (issue 5).

# Plays the planner and two ODrive axes against a real haul-agent process.
add_executable(haul_agent_check agent_check.cc)
set_target_properties(haul_agent_check PROPERTIES OUTPUT_NAME haul-agent-check)
target_link_libraries(haul_agent_check PRIVATE haul::can haul::odrive_sim haul::idl haul::common
                      Threads::Threads)
haul_warnings(haul_agent_check)

# Plays ODrive axes on a bus and prints what the host sent them (notify, stop and security tests).
add_executable(haul_odrive_peer odrive_peer.cc)
set_target_properties(haul_odrive_peer PROPERTIES OUTPUT_NAME haul-odrive-peer)
target_link_libraries(haul_odrive_peer PRIVATE haul::can haul::odrive_sim haul::common)
haul_warnings(haul_odrive_peer)

if(HAUL_BUILD_TESTS)
  set(HAUL_AGENT_BEHAVIOUR_ARGS
    ${CMAKE_CURRENT_SOURCE_DIR}/agent_behaviour_test.sh $<TARGET_FILE:haul_agent>
    $<TARGET_FILE:haul_agent_check> ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)

  # The userspace bus, on the host itself.
  add_test(NAME agent_unixbus_test COMMAND bash ${HAUL_AGENT_BEHAVIOUR_ARGS} unixbus)
  set_tests_properties(agent_unixbus_test PROPERTIES TIMEOUT 90 LABELS "integration;agent")

  # SocketCAN on vcan0: the host's, else a QEMU guest's (tests/vcan/README.md; one guest at a
  # time, beside the host's tests), else user-mode Linux.
  add_test(NAME agent_vcan_test
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/vcan/run_in_vcan.sh
            bash ${HAUL_AGENT_BEHAVIOUR_ARGS} socketcan:vcan0)
  set_tests_properties(agent_vcan_test PROPERTIES RESOURCE_LOCK qemu_guest TIMEOUT 150
    ENVIRONMENT "${HAUL_VCAN_ENV}" LABELS "integration;agent;vcan")

  # What the systemd unit relies on (deploy/systemd/haul-agent@.service): READY=1 and WATCHDOG=1
  # at the rate WATCHDOG_USEC asks for, none while the process is stopped (real time: alone);
  # and ExecStopPost's --stop-motors idling both controllers after a SIGKILL.
  set(HAUL_AGENT_SYSTEMD_ARGS $<TARGET_FILE:haul_agent> $<TARGET_FILE:haul_odrive_peer>
    $<TARGET_FILE:haul_security_probe> ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  add_test(NAME agent_watchdog_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/agent_systemd_test.sh
    watchdog ${HAUL_AGENT_SYSTEMD_ARGS})
  set_tests_properties(agent_watchdog_test PROPERTIES RESOURCE_LOCK host_realtime TIMEOUT 60
    LABELS "integration;agent;systemd")
  add_test(NAME agent_stop_motors_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/agent_systemd_test.sh stop-after-crash
            ${HAUL_AGENT_SYSTEMD_ARGS})
  set_tests_properties(agent_stop_motors_test PROPERTIES TIMEOUT 60
    LABELS "integration;agent;systemd")
  # agent.realtime_priority and agent.lock_memory: used where allowed, warned about where not.
  add_test(NAME agent_realtime_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/agent_systemd_test.sh realtime
            ${HAUL_AGENT_SYSTEMD_ARGS})
  set_tests_properties(agent_realtime_test PROPERTIES TIMEOUT 60
    LABELS "integration;agent;systemd")

  # The transports' unit tests again where SocketCAN is real (vcan0); the SocketCAN case fails
  # there rather than skip.
  add_test(NAME can_bus_vcan_test
    COMMAND env HAUL_REQUIRE_VCAN=1 bash ${PROJECT_SOURCE_DIR}/tests/vcan/run_in_vcan.sh
            $<TARGET_FILE:can_bus_test>)
  set_tests_properties(can_bus_vcan_test PROPERTIES RESOURCE_LOCK qemu_guest TIMEOUT 120
    ENVIRONMENT "${HAUL_VCAN_ENV}" LABELS "integration;agent;vcan")

  # The dry run's output, byte for byte (golden: 0.1 m/s straight on robot 1).
  add_test(NAME agent_dry_run_test
    COMMAND $<TARGET_FILE:haul_agent> --config ${PROJECT_SOURCE_DIR}/deploy/config/team.yaml
            --robot 1 --can can0 --dry-run --twist 0.1,0)
  set_tests_properties(agent_dry_run_test PROPERTIES TIMEOUT 10 LABELS "agent"
    PASS_REGULAR_EXPRESSION
    "^\\(0\\.000000\\) can0 02D#6AEEF63E00000000\n\\(0\\.000000\\) can0 04D#6AEEF6BE00000000\n$")
  # Unknown flags: exit status 2 and the flag named.
  add_test(NAME agent_bad_flag_test
    COMMAND bash -c "\"$0\" --config x.yaml --robot 1 --bogus 2>&1; test $? -eq 2"
            $<TARGET_FILE:haul_agent>)
  set_tests_properties(agent_bad_flag_test PROPERTIES TIMEOUT 10 LABELS "agent"
    PASS_REGULAR_EXPRESSION "haul-agent: unknown flag '--bogus'")
endif()

if(HAUL_BUILD_TESTS)
  # The runner fails, never skips, when it finds no way to a vcan0.
  add_test(NAME vcan_runner_fails_without_vcan_test
    COMMAND env HAUL_VCAN_WAYS=qemu,uml HAUL_QEMU=/nonexistent/qemu HAUL_UML=/nonexistent/linux.uml
            bash -c "bash \"$0\" true 2>&1; test $? -eq 1"
            ${PROJECT_SOURCE_DIR}/tests/vcan/run_in_vcan.sh)
  set_tests_properties(vcan_runner_fails_without_vcan_test PROPERTIES TIMEOUT 20 LABELS "vcan"
    PASS_REGULAR_EXPRESSION "FAILED: no way to a vcan0 here \\(tried qemu,uml\\)")
  # A way it does not know is refused with its name, exit 2.
  add_test(NAME vcan_runner_bad_way_test
    COMMAND env HAUL_VCAN_WAYS=host,kvm bash -c "bash \"$0\" true 2>&1; test $? -eq 2"
            ${PROJECT_SOURCE_DIR}/tests/vcan/run_in_vcan.sh)
  set_tests_properties(vcan_runner_bad_way_test PROPERTIES TIMEOUT 20 LABELS "vcan"
    PASS_REGULAR_EXPRESSION "expected host, netns, qemu or uml, got 'kvm'")
endif()
