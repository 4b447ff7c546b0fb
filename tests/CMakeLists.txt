# Tests that cross processes: real processes over real DDS (and, later, (v)CAN).

add_executable(haul_dds_smoke dds_smoke/main.cc)
set_target_properties(haul_dds_smoke PROPERTIES OUTPUT_NAME haul-dds-smoke)
target_link_libraries(haul_dds_smoke PRIVATE haul::idl haul::common)
haul_warnings(haul_dds_smoke)

if(HAUL_BUILD_TESTS)
  # Two processes exchange RobotCommand and RobotStatus on loopback with the XML profile
  # loaded, inside a private network namespace when the test may make one.
  add_test(NAME dds_exchange_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_exchange_test.sh
            $<TARGET_FILE:haul_dds_smoke> ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(dds_exchange_test PROPERTIES TIMEOUT 45 LABELS "integration;dds")
endif()

# Each module's cross-process tests live in a folder of their own.
add_subdirectory(agent)
add_subdirectory(mocap)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(e2e)
add_subdirectory(drills)
