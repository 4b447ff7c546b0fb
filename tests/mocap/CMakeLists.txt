# Cross-process tests of mocap_bridge (issue 6): a capture written by the test replayed over
# real UDP through the bridge onto DDS, the --decode contract, and the NatNet decoder fuzzer.

add_executable(haul_mocap_make_capture make_capture.cc)
set_target_properties(haul_mocap_make_capture PROPERTIES OUTPUT_NAME haul-mocap-make-capture)
target_link_libraries(haul_mocap_make_capture PRIVATE haul::mocap_bridge)
haul_warnings(haul_mocap_make_capture)

add_executable(haul_mocap_listen listen.cc)
set_target_properties(haul_mocap_listen PROPERTIES OUTPUT_NAME haul-mocap-listen)
target_link_libraries(haul_mocap_listen PRIVATE haul::mocap_bridge haul::idl)
haul_warnings(haul_mocap_listen)
