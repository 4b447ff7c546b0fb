cmake_minimum_required(VERSION 3.22)
project(haul VERSION 0.1.0 LANGUAGES CXX C)  # C: Cyclone DDS's generated types

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HAUL_WERROR "Treat warnings in haul's own code as errors (on in CI)" OFF)
option(HAUL_BUILD_TESTS "Build haul's tests" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HaulHelpers)

# Every dependency comes from Debian's packages; nothing is downloaded at build time.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(NLopt REQUIRED)
if(TARGET NLopt::nlopt_cxx)
  set(HAUL_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(HAUL_NLOPT_TARGET NLopt::nlopt)
endif()
find_package(OpenSSL REQUIRED)  # DDS Security files are checked before Fast DDS sees them
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
find_program(FASTDDSGEN fastddsgen REQUIRED)
# Eclipse Cyclone DDS: the second DDS implementation, for the programs that play ROS 2 nodes.
find_package(CycloneDDS REQUIRED)
find_program(CYCLONEDDS_IDLC idlc REQUIRED)
if(HAUL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(common)
add_subdirectory(idl)
# The protocols, each a library of its own inside the component that speaks it first.
add_subdirectory(robot_agent/can)
add_subdirectory(mocap_bridge/natnet)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(robot_agent)
add_subdirectory(mocap_bridge)
add_subdirectory(bench)
add_subdirectory(tests)
add_subdirectory(deploy)

# Every unit test executable: what the asan preset builds (CMakePresets.json).
get_property(haul_unit_tests GLOBAL PROPERTY HAUL_UNIT_TESTS)
add_custom_target(haul_unit_tests DEPENDS ${haul_unit_tests})
