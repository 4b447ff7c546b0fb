# DDS Security across processes (issue 9): who may drive the robots, and what it costs.

# One participant of a team as any role, with or without the team's security files.
add_executable(haul_security_probe probe.cc)
set_target_properties(haul_security_probe PROPERTIES OUTPUT_NAME haul-security-probe)
target_link_libraries(haul_security_probe PRIVATE haul::idl haul::common)
haul_warnings(haul_security_probe)
