# haul::mocap_bridge: the NatNet client session, replay sources, the frame mapping to
# MocapFrame, the haul-mocap-bridge process and the haul-natnet-replay tool (see README.md).
# NatNet itself (decoder, encoder, the Motive stand-in) is haul::natnet (natnet/).

add_library(haul_mocap_bridge
  src/natnet_session.cc
  src/natnet_source.cc
  src/source_frame.cc
  src/frame_mapper.cc
  src/latency.cc
  src/pcap_udp.cc
  src/replay_sources.cc
  src/sources.cc
)
add_library(haul::mocap_bridge ALIAS haul_mocap_bridge)
target_include_directories(haul_mocap_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_mocap_bridge PUBLIC haul::natnet haul::idl haul::common
                      PRIVATE PkgConfig::PCAP)
haul_warnings(haul_mocap_bridge)

add_executable(haul_mocap_bridge_main src/main.cc)
set_target_properties(haul_mocap_bridge_main PROPERTIES OUTPUT_NAME haul-mocap-bridge)
target_link_libraries(haul_mocap_bridge_main PRIVATE haul::mocap_bridge)
haul_warnings(haul_mocap_bridge_main)

add_executable(haul_natnet_replay src/natnet_replay_main.cc)
set_target_properties(haul_natnet_replay PROPERTIES OUTPUT_NAME haul-natnet-replay)
target_include_directories(haul_natnet_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_natnet_replay PRIVATE haul::mocap_bridge)
haul_warnings(haul_natnet_replay)

# Speed figures (prints, asserts nothing): decoder frames/s, bridge latency to the DDS write.
add_executable(haul_mocap_bench bench/mocap_bench.cc)
set_target_properties(haul_mocap_bench PROPERTIES OUTPUT_NAME haul-mocap-bench)
target_link_libraries(haul_mocap_bench PRIVATE haul::mocap_bridge Threads::Threads)
haul_warnings(haul_mocap_bench)

haul_add_test(mocap_natnet_session_test SOURCES test/natnet_session_test.cc
  LIBS haul::mocap_bridge)
haul_add_test(mocap_frame_mapper_test SOURCES test/frame_mapper_test.cc LIBS haul::mocap_bridge)
haul_add_test(mocap_sources_test SOURCES test/sources_test.cc LIBS haul::mocap_bridge Threads::Threads
  TIMEOUT 60)
