# haul::can: the CAN bus (SocketCAN, the userspace unixbus, an in-memory hub) and the ODrive CAN
# Simple codec, shared by the agent (robot_agent/), the plant simulator and the ROS 2 base
# (sim/), the drills (bench/) and the test peers (tests/agent, tests/sim). See README.md.
add_library(haul_can
  src/can_frame.cc
  src/can_bus.cc
  src/socketcan_bus.cc
  src/unix_bus.cc
  src/odrive_can_simple.cc
)
add_library(haul::can ALIAS haul_can)
target_include_directories(haul_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_can PUBLIC haul::common Threads::Threads)
haul_warnings(haul_can)

haul_add_test(can_codec_test SOURCES test/odrive_can_simple_test.cc LIBS haul::can)
haul_add_test(can_bus_test SOURCES test/can_bus_test.cc LIBS haul::can)
