# Placeholder target until this module's issue lands; see README.md.
add_library(haul_robot_agent INTERFACE)
add_library(haul::robot_agent ALIAS haul_robot_agent)
