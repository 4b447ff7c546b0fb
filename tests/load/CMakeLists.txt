# The timing-sensitive work beside a busy host (load_test.sh): a short form in the suite.
if(HAUL_BUILD_TESTS)
  # One demo mission, the three drills that used to fail under load (a restarted planner heard
  # late, a restarted agent, a silent controller) and five secure starts, beside stress-ng
  # --cpu 2 and another team's missions. It brings its own load: alone.
  add_test(NAME load_short_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/load_test.sh --build ${CMAKE_BINARY_DIR} --tools ${CMAKE_BINARY_DIR}
            --missions 1 --drills planner_crash,agent_crash_restart,motor_fault_silent
            --secure-starts 5 --neighbours cpu,team)
  set_tests_properties(load_short_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 600
    LABELS "integration;load;timing")
endif()
