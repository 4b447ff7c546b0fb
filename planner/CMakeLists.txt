add_library(haul_planner INTERFACE)
add_library(haul::planner ALIAS haul_planner)
