# Placeholder target until this module's issue lands; see README.md.
add_library(haul_mocap_bridge INTERFACE)
add_library(haul::mocap_bridge ALIAS haul_mocap_bridge)
