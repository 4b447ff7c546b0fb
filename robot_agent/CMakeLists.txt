# robot_agent (issue 5): the agent that runs on each robot. The CAN bus and the ODrive codec it
# drives are haul::can (can/); the simulated ODrive axes its tests play are haul::odrive_sim
# (sim/).

# haul::robot_agent: the agent's logic (commands, limits, watchdog, protocol seam); no threads,
# no DDS, no real time.
add_library(haul_robot_agent
  src/diff_drive.cc
  src/odrive_driver.cc
  src/agent.cc
)
add_library(haul::robot_agent ALIAS haul_robot_agent)
target_include_directories(haul_robot_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_robot_agent PUBLIC haul::can haul::common haul::idl)
haul_warnings(haul_robot_agent)

# haul-agent: the process (DDS, CAN reader thread, control loop, sd_notify, CLI).
add_library(haul_agent_runtime STATIC
  src/cli.cc
  src/realtime.cc
  src/runner.cc
)
# Its headers (src/cli.h, src/runner.h) are internal: only haul-agent and its CLI test use them.
target_include_directories(haul_agent_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_agent_runtime PUBLIC haul::robot_agent PRIVATE PkgConfig::SYSTEMD
                      Threads::Threads)
haul_warnings(haul_agent_runtime)

add_executable(haul_agent src/main.cc)
set_target_properties(haul_agent PROPERTIES OUTPUT_NAME haul-agent)
target_link_libraries(haul_agent PRIVATE haul_agent_runtime)
haul_warnings(haul_agent)

# Latency, CPU and memory of a running haul-agent at 50 Hz (prints figures; not a test).
add_executable(haul_agent_bench bench/agent_bench.cc)
set_target_properties(haul_agent_bench PROPERTIES OUTPUT_NAME haul-agent-bench)
target_link_libraries(haul_agent_bench PRIVATE haul::can haul::odrive_sim haul::idl haul::common)
haul_warnings(haul_agent_bench)

haul_add_test(robot_agent_diff_drive_test SOURCES test/diff_drive_test.cc
  LIBS haul::robot_agent)
haul_add_test(robot_agent_agent_test SOURCES test/agent_test.cc
  LIBS haul::robot_agent haul::odrive_sim)
haul_add_test(robot_agent_cli_test SOURCES test/cli_test.cc LIBS haul_agent_runtime)
if(TARGET robot_agent_cli_test)
  target_include_directories(robot_agent_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(robot_agent_cli_test PRIVATE
    HAUL_TEAM_FILE="${PROJECT_SOURCE_DIR}/deploy/config/team.yaml")
endif()
