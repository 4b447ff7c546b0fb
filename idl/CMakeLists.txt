add_library(haul_idl INTERFACE)
