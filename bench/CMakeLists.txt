add_library(haul_bench INTERFACE)
add_library(haul::bench ALIAS haul_bench)
