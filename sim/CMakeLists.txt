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

# haul::odrive_sim: simulated ODrive axes on a CAN bus (haul/sim/odrive_axis_sim.h), the motor
# controllers the plant, the ROS 2 base's tests, the agent's tests and the test peers play.
add_library(haul_odrive_sim src/odrive_axis_sim.cc)
add_library(haul::odrive_sim ALIAS haul_odrive_sim)
target_include_directories(haul_odrive_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_odrive_sim PUBLIC haul::can haul::common Threads::Threads)
haul_warnings(haul_odrive_sim)
haul_add_test(sim_odrive_axis_sim_test SOURCES test/odrive_axis_sim_test.cc LIBS haul::odrive_sim)

# haul::plant (issue 7): the plant simulator's model (ODrive axes on CAN, robots, payload,
# mocap frames, scheduled faults) and haul-sim, the process that plays it in real time on a
# CAN bus and over NatNet/UDP in place of the robots and Motive (see sim/scenarios/README.md).
add_library(haul_plant
  src/plant_scenario.cc
  src/plant_axis.cc
  src/plant_mocap.cc
  src/plant.cc
  src/events_log.cc
)
add_library(haul::plant ALIAS haul_plant)
target_include_directories(haul_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_plant PUBLIC haul::sim haul::can haul::odrive_sim haul::natnet
                      haul::common)
haul_warnings(haul_plant)

add_executable(haul_sim_main src/haul_sim_main.cc)
set_target_properties(haul_sim_main PROPERTIES OUTPUT_NAME haul-sim)
target_link_libraries(haul_sim_main PRIVATE haul::plant)
haul_warnings(haul_sim_main)

haul_add_test(sim_events_log_test SOURCES test/events_log_test.cc LIBS haul::plant)
haul_add_test(sim_plant_scenario_test SOURCES test/plant_scenario_test.cc LIBS haul::plant)
haul_add_test(sim_plant_test SOURCES test/plant_test.cc
  LIBS haul::plant haul::robot_agent haul::mocap_bridge)

# haul::ros2_base (issue 10): a TurtleBot-like ROS 2 base driver for the simulated robots with
# interface ros2 (Twist in, the robot's ODrives on CAN through haul::agent::Agent, Odometry
# out), and haul-ros2-base, the process that plays it on Eclipse Cyclone DDS for haul-launch.
add_library(haul_ros2_base src/ros2_base.cc)
add_library(haul::ros2_base ALIAS haul_ros2_base)
target_include_directories(haul_ros2_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_ros2_base PUBLIC haul::robot_agent haul::can haul::idl haul::common)
haul_warnings(haul_ros2_base)

add_executable(haul_ros2_base_main src/ros2_base_main.cc)
set_target_properties(haul_ros2_base_main PROPERTIES OUTPUT_NAME haul-ros2-base)
target_link_libraries(haul_ros2_base_main PRIVATE haul::ros2_base haul::ros2_cyclone Threads::Threads)
haul_warnings(haul_ros2_base_main)

haul_add_test(sim_ros2_base_test SOURCES test/ros2_base_test.cc
  LIBS haul::ros2_base haul::odrive_sim)
