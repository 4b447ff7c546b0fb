add_library(haul_sim INTERFACE)
add_library(haul::sim ALIAS haul_sim)
