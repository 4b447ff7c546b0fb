# Tests that cross processes: real processes over real DDS and (v)CAN.
#
# Scheduling (ctest -j2 on 2 cores): the host's real-time runs take RESOURCE_LOCK host_realtime
# (one at a time; a light test or a QEMU guest may run beside them, as any load may on a robot);
# the QEMU guests take RESOURCE_LOCK qemu_guest (one at a time, about one host core; their time
# is virtual) and a high COST, so they start first and run beside the host's tests; only the
# load test (it makes its own load) runs alone (RUN_SERIAL).
# HAUL_VCAN_ENV: where run_in_vcan.sh keeps the QEMU kit (kernel, initramfs) in the build tree.
set(HAUL_VCAN_ENV "HAUL_QEMU_KIT=${CMAKE_BINARY_DIR}/vcan-qemu")

add_executable(haul_dds_smoke dds_smoke/main.cc)
set_target_properties(haul_dds_smoke PROPERTIES OUTPUT_NAME haul-dds-smoke)
target_link_libraries(haul_dds_smoke PRIVATE haul::idl haul::common)
haul_warnings(haul_dds_smoke)

# Long-lived participants hearing a restarted one (tests/dds_rematch/main.cc).
# Child processes a test driver reads line by line (the two tools below).
add_library(haul_test_children STATIC lib/children.cc)
target_include_directories(haul_test_children PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
haul_warnings(haul_test_children)

add_executable(haul_dds_rematch dds_rematch/main.cc)
set_target_properties(haul_dds_rematch PROPERTIES OUTPUT_NAME haul-dds-rematch)
target_link_libraries(haul_dds_rematch PRIVATE haul::idl haul::common haul_test_children)
haul_warnings(haul_dds_rematch)

if(HAUL_BUILD_TESTS)
  # Two processes exchange RobotCommand and RobotStatus on loopback with the XML profile
  # loaded, inside a private network namespace when the test may make one.
  add_test(NAME dds_exchange_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_exchange_test.sh
            $<TARGET_FILE:haul_dds_smoke> ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(dds_exchange_test PROPERTIES TIMEOUT 45 LABELS "integration;dds")

  # The participant profiles: loopback only, through a Discovery Server (and not without one),
  # and the 3 s participant lease that drops a dead process.
  add_test(NAME dds_profiles_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_profiles_test.sh
            $<TARGET_FILE:haul_dds_smoke> $<TARGET_FILE:haul_security_probe>
            ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml
            ${CMAKE_CURRENT_SOURCE_DIR}/agent/team_agent_test.yaml)
  set_tests_properties(dds_profiles_test PROPERTIES TIMEOUT 90 LABELS "integration;dds")

  # A SIGKILLed and restarted participant is re-matched by every other within 1 s, 20 times of
  # 20, on the default and the loopback participant profile.
  add_test(NAME dds_rematch_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_rematch_test.sh
            $<TARGET_FILE:haul_dds_rematch> ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(dds_rematch_test PROPERTIES TIMEOUT 240 LABELS "integration;dds;timing")
endif()

if(HAUL_BUILD_TESTS)
  # Issue 19: bad flags and files are refused with the flag or key, the value and exit 2.
  add_test(NAME bad_input_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_test.sh ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(bad_input_test PROPERTIES TIMEOUT 300 LABELS "integration;cli")
  # Issue 17: the READMEs' key tables are the loaders' schemas.
  add_test(NAME config_keys_doc_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/keys_test.sh
            $<TARGET_FILE:haul_config_keys> ${PROJECT_SOURCE_DIR})
  # Not "unit": its program is not a unit-test target (the asan preset builds only those).
  set_tests_properties(config_keys_doc_test PROPERTIES TIMEOUT 60 LABELS "docs")
endif()

# Each module's cross-process tests live in a folder of their own.
add_subdirectory(agent)
add_subdirectory(mocap)
add_subdirectory(fuzz)  # after mocap: it finds clang++ and its libFuzzer
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(ros2)
add_subdirectory(e2e)
add_subdirectory(security)

if(HAUL_BUILD_TESTS)
  # `cmake --install` to a temporary prefix; every systemd unit through systemd-analyze verify.
  add_test(NAME deploy_install_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/deploy_install_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(deploy_install_test PROPERTIES TIMEOUT 60 LABELS "deploy;systemd")

  # The robot side under a real systemd (PID 1 in a QEMU guest), installed as deploy/README.md
  # says: READY only in closed loop, the watchdog, ExecStopPost=, the start limit, the hardening;
  # judged from vcan0's frames and `systemctl show` (tests/deploy/systemd_guest_test.sh).
  add_test(NAME systemd_guest_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/systemd_guest_test.sh ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deploy/systemd-guest)
  set_tests_properties(systemd_guest_test PROPERTIES TIMEOUT 900 RESOURCE_LOCK qemu_guest
    COST 800 ENVIRONMENT "${HAUL_VCAN_ENV}" LABELS "integration;deploy;systemd;vcan;qemu")
endif()
add_subdirectory(drills)
add_subdirectory(load)

if(HAUL_BUILD_TESTS)
  # The unit tests again, built with ASan + UBSan (preset asan, build/asan) and run there. Its
  # build takes both cores: not beside a host real-time run (RESOURCE_LOCK host_realtime), but
  # a QEMU guest, whose time is virtual, may run beside it (tests/asan/asan_unit_test.sh).
  add_test(NAME asan_unit_tests
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/asan/asan_unit_test.sh ${PROJECT_SOURCE_DIR} 2)
  set_tests_properties(asan_unit_tests PROPERTIES TIMEOUT 3000 RESOURCE_LOCK host_realtime
    LABELS "asan;sanitizer")
endif()
