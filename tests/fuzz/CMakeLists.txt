# libFuzzer targets beside the NatNet one (tests/mocap): the agent's CAN input and command path,
# and the YAML loaders (team, scenario, plant scenario, drill). Each is compiled by clang++ on
# its own with -fsanitize=fuzzer,address,undefined, and run by ctest for a short time from the
# checked-in seed corpus in corpus/. For a longer run, see tests/fuzz/README.md.

if(NOT HAUL_BUILD_TESTS OR NOT HAUL_CLANGXX OR NOT HAUL_CLANG_FUZZER_WORKS)
  message(STATUS "no clang++ with libFuzzer: the agent and YAML fuzzers are not built")
  return()
endif()

set(fuzz_flags -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
               -fno-sanitize-recover=undefined)
set(src ${PROJECT_SOURCE_DIR})
set(includes -I${src}/common/include -I${src}/idl/include -I${src}/robot_agent/can/include
             -I${src}/robot_agent/include)

# The agent's logic and everything it calls, all instrumented; yaml-cpp and OpenSSL only for
# the team-config code Validate() lives in.
set(agent_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/agent_fuzz.cc
  ${src}/robot_agent/src/agent.cc ${src}/robot_agent/src/odrive_driver.cc
  ${src}/robot_agent/src/diff_drive.cc ${src}/robot_agent/can/src/odrive_can_simple.cc
  ${src}/robot_agent/can/src/can_frame.cc ${src}/idl/src/messages.cc
  ${src}/common/src/se2.cc ${src}/common/src/clock.cc ${src}/common/src/bounds.cc
  ${src}/common/src/team_config.cc ${src}/common/src/team_schema.cc ${src}/common/src/yaml_config.cc
  ${src}/common/src/dds_security.cc ${src}/common/src/diff_drive.cc)
set(agent_fuzzer ${CMAKE_CURRENT_BINARY_DIR}/haul-agent-fuzzer)
add_custom_command(OUTPUT ${agent_fuzzer}
  COMMAND ${HAUL_CLANGXX} ${fuzz_flags} ${includes} ${agent_sources} -lyaml-cpp -lcrypto
          -o ${agent_fuzzer}
  DEPENDS ${agent_sources}
  COMMENT "clang++ -fsanitize=fuzzer,address,undefined: the agent's CAN and command fuzzer"
  VERBATIM)
add_custom_target(haul_agent_fuzzer ALL DEPENDS ${agent_fuzzer})

# The loaders are compiled instrumented; what they call (the planner's presets, the NatNet
# version names, ...) comes from haul's own static libraries of this build.
set(yaml_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/yaml_fuzz.cc
  ${src}/common/src/bounds.cc ${src}/common/src/team_config.cc ${src}/common/src/team_schema.cc
  ${src}/common/src/yaml_config.cc
  ${src}/sim/src/scenario.cc ${src}/sim/src/plant_scenario.cc ${src}/bench/src/drill_spec.cc)
set(yaml_libs haul_sim haul_planner haul_mocap_bridge haul_natnet haul_can haul_idl haul_common)
set(yaml_lib_files)
foreach(lib ${yaml_libs})
  list(APPEND yaml_lib_files $<TARGET_FILE:${lib}>)
endforeach()
set(yaml_fuzzer ${CMAKE_CURRENT_BINARY_DIR}/haul-yaml-fuzzer)
add_custom_command(OUTPUT ${yaml_fuzzer}
  COMMAND ${HAUL_CLANGXX} ${fuzz_flags} -DHAUL_SOURCE_DIR="${src}" ${includes}
          -I${src}/sim/include -I${src}/planner/include -I${src}/mocap_bridge/natnet/include
          -I${src}/mocap_bridge/include
          -I${src}/bench/include -I${EIGEN3_INCLUDE_DIR} ${yaml_sources} ${yaml_lib_files}
          -lyaml-cpp -lcrypto -lceres -lglog -lpcap -lfastrtps -lfastcdr -lnlopt -lpthread
          -o ${yaml_fuzzer}
  DEPENDS ${yaml_sources} ${yaml_libs}
  COMMENT "clang++ -fsanitize=fuzzer,address,undefined: the YAML loaders' fuzzer"
  VERBATIM)
add_custom_target(haul_yaml_fuzzer ALL DEPENDS ${yaml_fuzzer})

add_test(NAME fuzz_agent
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_test.sh ${agent_fuzzer}
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus/agent 20 1024)
set_tests_properties(fuzz_agent PROPERTIES TIMEOUT 120 LABELS "fuzz;agent")
add_test(NAME fuzz_yaml_loaders
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_test.sh ${yaml_fuzzer}
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus/yaml 30 8192)
set_tests_properties(fuzz_yaml_loaders PROPERTIES TIMEOUT 150 LABELS "fuzz;config")
