# Cross-process tests of mocap_bridge (issue 6): a capture written by the test replayed over
# real UDP (unicast and multicast) through the bridge onto DDS, the --decode contract, and the
# NatNet decoder fuzzer.

add_executable(haul_mocap_make_capture make_capture.cc)
set_target_properties(haul_mocap_make_capture PROPERTIES OUTPUT_NAME haul-mocap-make-capture)
target_link_libraries(haul_mocap_make_capture PRIVATE haul::mocap_bridge)
haul_warnings(haul_mocap_make_capture)

add_executable(haul_mocap_listen listen.cc)
set_target_properties(haul_mocap_listen PROPERTIES OUTPUT_NAME haul-mocap-listen)
target_link_libraries(haul_mocap_listen PRIVATE haul::mocap_bridge haul::idl)
haul_warnings(haul_mocap_listen)

if(HAUL_BUILD_TESTS)
  # The capture served over real UDP to the bridge (unicast on 127.0.0.1), in both layouts.
  foreach(version 4.1 3.1)
    string(REPLACE "." "" tag ${version})
    add_test(NAME mocap_replay_test_v${tag}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mocap_replay_test.sh
              $<TARGET_FILE:haul_mocap_bridge_main> $<TARGET_FILE:haul_natnet_replay>
              $<TARGET_FILE:haul_mocap_make_capture> $<TARGET_FILE:haul_mocap_listen>
              ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml ${version})
    set_tests_properties(mocap_replay_test_v${tag} PROPERTIES TIMEOUT 45
      LABELS "integration;dds;mocap")
  endforeach()
  # Multicast on loopback (239.255.42.99) needs the private network namespace; skipped without.
  add_test(NAME mocap_replay_test_multicast
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mocap_replay_test.sh
            $<TARGET_FILE:haul_mocap_bridge_main> $<TARGET_FILE:haul_natnet_replay>
            $<TARGET_FILE:haul_mocap_make_capture> $<TARGET_FILE:haul_mocap_listen>
            ${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml 4.1 multicast)
  set_tests_properties(mocap_replay_test_multicast PROPERTIES TIMEOUT 45 SKIP_RETURN_CODE 77
    LABELS "integration;dds;mocap")

  add_test(NAME mocap_cli_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mocap_cli_test.sh
            $<TARGET_FILE:haul_mocap_bridge_main>)
  set_tests_properties(mocap_cli_test PROPERTIES TIMEOUT 60 LABELS "integration;mocap")

  # libFuzzer over the decoder: compiled by clang++ on its own (the decoder needs only the
  # standard library), run for a bounded time by ctest.
  find_program(HAUL_CLANGXX NAMES clang++-14 clang++)
  if(HAUL_CLANGXX AND NOT DEFINED HAUL_CLANG_FUZZER_WORKS)
    # clang without its libFuzzer runtime (libclang-rt-*-dev) would break the whole build.
    set(probe ${CMAKE_CURRENT_BINARY_DIR}/fuzzer_probe.cc)
    file(WRITE ${probe} "#include <cstdint>\n#include <cstddef>\nextern \"C\" int "
         "LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
    execute_process(
      COMMAND ${HAUL_CLANGXX} -fsanitize=fuzzer,address,undefined ${probe} -o ${probe}.bin
      RESULT_VARIABLE probe_status OUTPUT_QUIET ERROR_QUIET)
    if(probe_status EQUAL 0)
      set(HAUL_CLANG_FUZZER_WORKS ON CACHE INTERNAL "clang++ links -fsanitize=fuzzer")
    else()
      set(HAUL_CLANG_FUZZER_WORKS OFF CACHE INTERNAL "clang++ links -fsanitize=fuzzer")
    endif()
  endif()
  if(HAUL_CLANGXX AND HAUL_CLANG_FUZZER_WORKS)
    set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/haul-natnet-fuzzer)
    set(encoder ${HAUL_NATNET_ENCODER_SOURCE})
    set(assert_h ${PROJECT_SOURCE_DIR}/common/include/haul/common/assert.h)
    add_custom_command(OUTPUT ${fuzzer}
      COMMAND ${HAUL_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
              -fno-sanitize-recover=undefined -I${HAUL_NATNET_INCLUDE_DIR}
              -I${PROJECT_SOURCE_DIR}/common/include
              ${CMAKE_CURRENT_SOURCE_DIR}/natnet_fuzz.cc ${HAUL_NATNET_DECODER_SOURCE} ${encoder}
              -o ${fuzzer}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/natnet_fuzz.cc ${HAUL_NATNET_DECODER_SOURCE} ${encoder}
              ${HAUL_NATNET_INCLUDE_DIR}/haul/natnet/natnet.h
              ${HAUL_NATNET_INCLUDE_DIR}/haul/natnet/natnet_encoder.h ${assert_h}
      COMMENT "clang++ -fsanitize=fuzzer,address,undefined: the NatNet decoder fuzzer"
      VERBATIM)
    add_custom_target(haul_natnet_fuzzer ALL DEPENDS ${fuzzer})
    add_test(NAME mocap_natnet_fuzz
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/natnet_fuzz_test.sh ${fuzzer}
              $<TARGET_FILE:haul_mocap_make_capture> 30)
    set_tests_properties(mocap_natnet_fuzz PROPERTIES TIMEOUT 120 LABELS "fuzz;mocap")
  else()
    message(STATUS "no clang++ with libFuzzer: the NatNet decoder fuzzer is not built")
  endif()
endif()
