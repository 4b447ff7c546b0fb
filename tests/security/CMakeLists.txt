# DDS Security across processes (issue 9): who may drive the robots, and what it costs.

# One participant of a team as any role, with or without the team's security files.
add_executable(haul_security_probe probe.cc)
set_target_properties(haul_security_probe PROPERTIES OUTPUT_NAME haul-security-probe)
target_link_libraries(haul_security_probe PRIVATE haul::idl haul::common)
haul_warnings(haul_security_probe)

# Secure team starts, timed: every participant authenticated and every topic heard.
add_executable(haul_secure_start secure_start.cc)
set_target_properties(haul_secure_start PROPERTIES OUTPUT_NAME haul-secure-start)
target_link_libraries(haul_secure_start PRIVATE haul::idl haul::common haul_test_children)
haul_warnings(haul_secure_start)

if(HAUL_BUILD_TESTS)
  # Who may drive robot 1 and publish mocap with DDS Security on (no certificate, robot 3's
  # certificate with its own, a rogue CA's and self-signed permissions; the planner as the
  # control), and bad files refused with an error naming them. Real time: alone.
  add_test(NAME security_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh $<TARGET_FILE:haul_agent>
            $<TARGET_FILE:haul_odrive_peer> $<TARGET_FILE:haul_security_probe>
            ${PROJECT_SOURCE_DIR}/deploy/security/haul-security
            ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml)
  set_tests_properties(security_test PROPERTIES RESOURCE_LOCK host_realtime TIMEOUT 120
    LABELS "integration;security")

  # Secure team starts in a row (the simulated team's eight participants at once, each its own
  # identity): every pair authenticated and every topic heard within 10 s, every time.
  add_test(NAME secure_start_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_start_test.sh
            $<TARGET_FILE:haul_secure_start> ${PROJECT_SOURCE_DIR}/deploy/security/haul-security
            ${PROJECT_SOURCE_DIR}/sim/scenarios/exp3_team.yaml 20 10)
  set_tests_properties(secure_start_test PROPERTIES TIMEOUT 300
    LABELS "integration;security;timing")
endif()
