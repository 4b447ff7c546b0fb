# haul::natnet: OptiTrack NatNet without a vendor SDK: the decoder, the encoder, a minimal
# NatNet server standing in for Motive, and the UDP socket under them (see README.md). The
# bridge's client (mocap_bridge/), the plant simulator (sim/ haul-sim), haul-natnet-replay and
# the tests build on it. Standard library only: no haul dependency.

# The decoder and the encoder alone, standard library only: the fuzzer (tests/mocap) compiles
# them on their own with clang.
set(HAUL_NATNET_DECODER_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/natnet_decode.cc
  CACHE INTERNAL "NatNet decoder source, for the fuzzer")
set(HAUL_NATNET_ENCODER_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/natnet_encode.cc
  CACHE INTERNAL "NatNet encoder source, for the fuzzer")
set(HAUL_NATNET_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  CACHE INTERNAL "haul::natnet public headers, for the fuzzer")

add_library(haul_natnet
  src/natnet_decode.cc
  src/natnet_encode.cc
  src/natnet_server.cc
  src/udp_socket.cc
)
add_library(haul::natnet ALIAS haul_natnet)
target_include_directories(haul_natnet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
haul_warnings(haul_natnet)

haul_add_test(natnet_codec_test SOURCES test/natnet_test.cc LIBS haul::natnet)
