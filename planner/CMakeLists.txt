# haul::planner: MR.CAP's centroid factor graph on Ceres, and the per-robot mapping.
add_library(haul_planner
  src/problem.cc
  src/factors.cc
  src/planner.cc
  src/formation.cc
  src/detour.cc
)
add_library(haul::planner ALIAS haul_planner)
target_include_directories(haul_planner
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_planner PUBLIC haul::common PRIVATE Ceres::ceres)
haul_warnings(haul_planner)

haul_add_test(planner_factors_test SOURCES test/factors_test.cc LIBS haul::planner Ceres::ceres)
target_include_directories(planner_factors_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
haul_add_test(planner_planner_test SOURCES test/planner_test.cc LIBS haul::planner)

# haul::baselines: the paper's MPC-C and MPC-P baselines on NLopt (AUGLAG and COBYLA), behind
# the same Planner interface as the factor graph.
add_library(haul_baselines src/mpc.cc src/methods.cc)
add_library(haul::baselines ALIAS haul_baselines)
target_include_directories(haul_baselines
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_baselines PUBLIC haul::planner PRIVATE ${HAUL_NLOPT_TARGET})
haul_warnings(haul_baselines)
haul_add_test(planner_mpc_test SOURCES test/mpc_test.cc LIBS haul::baselines)
target_include_directories(planner_mpc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
haul_add_test(planner_formation_test SOURCES test/formation_test.cc LIBS haul::planner)

# haul::planner_online: haul-planner's receding-horizon loop on measured poses (DDS-free, driven
# by the clock it is given), and the haul-planner process around it.
add_library(haul_planner_online src/online.cc src/online_inputs.cc src/ros2_adapters.cc)
add_library(haul::planner_online ALIAS haul_planner_online)
target_include_directories(haul_planner_online
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_planner_online PUBLIC haul::planner haul::baselines haul::idl haul::common)
haul_warnings(haul_planner_online)
# TeamWorld (test support, haul/planner/testing/team_world.h): a kinematic team under a payload
# for the online tests, the fake team of tests/planner, the Cyclone peer of tests/ros2 and the
# benchmark.
add_library(haul_planner_team_world STATIC testing/src/team_world.cc)
target_include_directories(haul_planner_team_world
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
target_link_libraries(haul_planner_team_world PUBLIC haul::idl haul::common)
haul_warnings(haul_planner_team_world)
haul_add_test(planner_online_test SOURCES test/online_test.cc
  LIBS haul::planner_online haul_planner_team_world)
haul_add_test(planner_ros2_adapters_test SOURCES test/ros2_adapters_test.cc
  LIBS haul::planner_online haul_planner_team_world)

add_executable(haul_planner_main src/planner_main.cc src/team_io.cc)
set_target_properties(haul_planner_main PROPERTIES OUTPUT_NAME haul-planner)
target_link_libraries(haul_planner_main PRIVATE haul::planner_online haul::idl haul::common)
haul_warnings(haul_planner_main)
haul_add_test(planner_team_io_test SOURCES test/team_io_test.cc src/team_io.cc
  LIBS haul::planner_online haul::idl haul::common)
if(TARGET planner_team_io_test)
  target_include_directories(planner_team_io_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()

# haul-monitor: the operator's terminal view of the live team (the model and screen are
# DDS-free in haul_team_monitor; the process adds the readers and the terminal).
# Its header (src/team_monitor.h) is internal: only the process and its test include it.
add_library(haul_team_monitor STATIC src/team_monitor.cc)
target_include_directories(haul_team_monitor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_team_monitor PUBLIC haul::planner_online haul::idl haul::common)
haul_warnings(haul_team_monitor)
add_executable(haul_monitor src/monitor_main.cc)
set_target_properties(haul_monitor PROPERTIES OUTPUT_NAME haul-monitor)
target_link_libraries(haul_monitor PRIVATE haul_team_monitor haul::idl haul::common)
haul_warnings(haul_monitor)
haul_add_test(planner_team_monitor_test SOURCES test/team_monitor_test.cc LIBS haul_team_monitor)
if(TARGET planner_team_monitor_test)
  target_include_directories(planner_team_monitor_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()

# haul-planner-online-bench: OnlineController's tick time in process for 4 and 16 robots.
add_executable(haul_planner_online_bench test/online_bench.cc)
set_target_properties(haul_planner_online_bench PROPERTIES OUTPUT_NAME haul-planner-online-bench)
target_link_libraries(haul_planner_online_bench PRIVATE haul::planner_online haul_planner_team_world)
haul_warnings(haul_planner_online_bench)
