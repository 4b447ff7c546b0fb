# haul::mocap_bridge: NatNet decoder and encoder, replay sources, the frame mapping to
# MocapFrame, and the haul-mocap-bridge process (see README.md).

# The decoder alone, standard library only: the fuzzer compiles it on its own with clang.
set(HAUL_NATNET_DECODER_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/natnet_decode.cc
  CACHE INTERNAL "NatNet decoder source, for the fuzzer")
set(HAUL_MOCAP_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  CACHE INTERNAL "mocap_bridge public headers, for the fuzzer")

add_library(haul_mocap_bridge
  src/natnet_decode.cc
  src/natnet_encode.cc
)
add_library(haul::mocap_bridge ALIAS haul_mocap_bridge)
target_include_directories(haul_mocap_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_mocap_bridge PUBLIC haul::idl haul::common)
haul_warnings(haul_mocap_bridge)

haul_add_test(mocap_natnet_test SOURCES test/natnet_test.cc LIBS haul::mocap_bridge)
