# haul::sim: offline, in-process kinematic simulation of the team and the mission runner that
# drives a planner through it. It lives here (not in planner/) because a later issue grows it
# into the full plant simulator, and because the planner library must not depend on a plant.
add_library(haul_sim
  src/team_sim.cc
  src/scenario.cc
  src/mission.cc
  src/metrics.cc
)
add_library(haul::sim ALIAS haul_sim)
target_include_directories(haul_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_sim PUBLIC haul::planner haul::common)
haul_warnings(haul_sim)

haul_add_test(sim_team_sim_test SOURCES test/team_sim_test.cc LIBS haul::sim)
haul_add_test(sim_mission_test SOURCES test/mission_test.cc LIBS haul::sim)
target_compile_definitions(sim_mission_test PRIVATE
  HAUL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/bench/scenarios")
haul_add_test(sim_scenario_test SOURCES test/scenario_test.cc LIBS haul::sim)
target_compile_definitions(sim_scenario_test PRIVATE
  HAUL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/bench/scenarios")
