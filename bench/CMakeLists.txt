# bench shows only include/haul/bench/ (cli.h, launch.h, truth.h, drill.h); everything else is
# private to its targets in src/, where the unit tests may reach too.

# haul::bench: metrics reports, the JSON writer and the haul-bench command line.
add_library(haul_bench
  src/report.cc
  src/cli.cc
  src/compare.cc
  src/flags.cc
  src/svg_plot.cc
  src/sweep.cc
  src/map_svg.cc
  src/scenes.cc
  src/scenes_cmd.cc
)
add_library(haul::bench ALIAS haul_bench)
# Unity builds (the asan preset) would merge compare.cc and sweep.cc, whose file-local names clash.
set_target_properties(haul_bench PROPERTIES UNITY_BUILD OFF)
target_include_directories(haul_bench
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_bench PUBLIC haul::sim haul::planner haul::baselines haul::common)
haul_warnings(haul_bench)
target_compile_definitions(haul_bench PRIVATE
  HAUL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/bench/scenarios")

haul_add_test(bench_cli_test SOURCES test/cli_test.cc LIBS haul::bench)
target_include_directories(bench_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(bench_cli_test PRIVATE
  HAUL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/bench/scenarios")
haul_add_test(bench_scenes_test SOURCES test/scenes_test.cc LIBS haul::bench TIMEOUT 300)
target_include_directories(bench_scenes_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
haul_add_test(bench_compare_test SOURCES test/compare_test.cc LIBS haul::bench TIMEOUT 300)
target_include_directories(bench_compare_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(bench_compare_test PRIVATE
  HAUL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/bench/scenarios")

# haul-launch: the whole simulated team through the real processes, with a report.
# Orchestration (launch.cc), options, process supervision, the fault schedule, ground truth, report.
add_library(haul_launch
  src/launch.cc
  src/launch_options.cc
  src/launch_processes.cc
  src/launch_schedule.cc
  src/launch_truth.cc
  src/launch_report.cc
  src/latency_svg.cc
  src/closed_loop.cc
)
target_include_directories(haul_launch
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_launch PUBLIC haul::bench haul::idl haul::common PRIVATE haul::plant)
haul_warnings(haul_launch)
add_executable(haul_launch_cli src/launch_main.cc)
set_target_properties(haul_launch_cli PROPERTIES OUTPUT_NAME haul-launch)
target_link_libraries(haul_launch_cli PRIVATE haul_launch)
haul_warnings(haul_launch_cli)
# haul-bench: the offline commands (haul::bench) and closed-loop (haul_launch's, the processes).
add_executable(haul_bench_cli src/main.cc)
set_target_properties(haul_bench_cli PROPERTIES OUTPUT_NAME haul-bench)
target_include_directories(haul_bench_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_bench_cli PRIVATE haul_launch)
haul_warnings(haul_bench_cli)
haul_add_test(bench_launch_test SOURCES test/launch_test.cc LIBS haul_launch)
target_include_directories(bench_launch_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
haul_add_test(bench_closed_loop_test SOURCES test/closed_loop_test.cc LIBS haul_launch haul::plant)
target_include_directories(bench_closed_loop_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(bench_closed_loop_test PRIVATE HAUL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# haul-drill: failure-injection drills (tests/drills) run through haul-launch's run.
add_library(haul_drill
  src/drill_spec.cc src/drill_files.cc
  src/drill_measure.cc
  src/drill_judge.cc
  src/drill_watch.cc
  src/drill_run.cc
)
target_include_directories(haul_drill
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_drill PUBLIC haul_launch haul::plant haul::can PRIVATE yaml-cpp)
target_compile_definitions(haul_drill PRIVATE HAUL_DRILL_DIR="${PROJECT_SOURCE_DIR}/tests/drills")
haul_warnings(haul_drill)
add_executable(haul_drill_cli src/drill_main.cc)
set_target_properties(haul_drill_cli PROPERTIES OUTPUT_NAME haul-drill)
target_link_libraries(haul_drill_cli PRIVATE haul_drill)
haul_warnings(haul_drill_cli)
add_executable(haul_drill_rogue src/rogue_main.cc)
set_target_properties(haul_drill_rogue PROPERTIES OUTPUT_NAME haul-drill-rogue)
target_link_libraries(haul_drill_rogue PRIVATE haul::idl haul::common)
haul_warnings(haul_drill_rogue)
# haul-drill finds the rogue next to itself.
add_dependencies(haul_drill_cli haul_drill_rogue)
haul_add_test(bench_drill_test SOURCES test/drill_test.cc LIBS haul_drill)
target_include_directories(bench_drill_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# haul-config-keys: the config files' key tables from their schemas (tests/docs/keys_test.sh).
add_executable(haul_config_keys src/keys_main.cc)
set_target_properties(haul_config_keys PROPERTIES OUTPUT_NAME haul-config-keys)
target_link_libraries(haul_config_keys PRIVATE haul_drill)
haul_warnings(haul_config_keys)
target_compile_definitions(bench_drill_test PRIVATE
  HAUL_DRILL_DIR="${PROJECT_SOURCE_DIR}/tests/drills")
